<?xml version="1.0" encoding="UTF-8"?>
<executable>
  <category>Shape Analysis.TubularShape</category>
  <title>PolypCandidates</title>
  <description><![CDATA[Computer-aided detection of polyps on a colon surface: the wall's curvature at the scale of polyps, cap-like regions of enough curvedness measured against the wall around them (height, base diameter, how elongated their base is), haustral folds, teniae, flat bumps and the tube's openings dropped. Writes one point per candidate at its top, in rank order, with its size, height and score; optionally the model with the ShapeIndex, Curvedness and PolypLikelihood arrays per vertex.]]></description>
  <version>0.1.0</version>
  <documentation-url>https://github.com/tubularshape/TubularShape#polyp-candidates</documentation-url>
  <license>BSD 3-Clause</license>
  <contributor>The TubularShape developers</contributor>
  <acknowledgements>Shape index and curvedness of the colon wall as polyp features, after Yoshida and Naeppi (2001).</acknowledgements>
  <parameters>
    <label>Input and output</label>
    <description>The colon and its candidates</description>
    <geometry type="model">
      <name>inputModel</name>
      <label>Colon model</label>
      <description>A colon surface (TubularSegment's, or parameterized by CylParam)</description>
      <channel>input</channel>
      <index>0</index>
    </geometry>
    <pointfile type="point" fileExtensions=".mrk.json">
      <name>candidates</name>
      <label>Candidates</label>
      <description>One point per candidate at its top (the point farthest into the lumen), labelled in rank order, its size (diameter at its base), height and score in its description</description>
      <channel>output</channel>
      <index>1</index>
    </pointfile>
    <geometry type="model">
      <name>outputModel</name>
      <longflag>outputModel</longflag>
      <label>Model with features</label>
      <description>The input with the point arrays ShapeIndex, Curvedness (1/mm) and PolypLikelihood (0 to 1); unfolded by VirtualDissection, the flat view shows them as overlays</description>
      <channel>output</channel>
    </geometry>
  </parameters>
  <parameters>
    <label>Detection</label>
    <description>What counts as a candidate</description>
    <double>
      <name>minimumSize</name>
      <longflag>minimumSize</longflag>
      <label>Minimum size (mm)</label>
      <description>Candidates whose base measures more than 1 mm less are dropped (the size is measured to about 1 mm); 6 mm is the size from which CT colonography reports polyps</description>
      <default>6</default>
      <constraints><minimum>0</minimum><maximum>100</maximum><step>0.5</step></constraints>
    </double>
    <string-enumeration>
      <name>sensitivity</name>
      <longflag>sensitivity</longflag>
      <label>Sensitivity</label>
      <description>low: fewer false candidates; high: more polyps found, more false candidates</description>
      <default>medium</default>
      <element>low</element>
      <element>medium</element>
      <element>high</element>
    </string-enumeration>
    <integer>
      <name>segment</name>
      <longflag>segment</longflag>
      <label>Segment</label>
      <description>For a surface of several segments (cell array Segment): the one to search; 0 searches them all</description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>1000000</maximum><step>1</step></constraints>
    </integer>
  </parameters>
  <parameters>
    <label>Results</label>
    <description>What the detection found</description>
    <integer>
      <name>candidateCount</name>
      <label>Candidates</label>
      <description>How many candidates were found</description>
      <channel>output</channel>
      <default>0</default>
    </integer>
    <integer>
      <name>regions</name>
      <label>Cap-like regions</label>
      <description>How many cap-like regions were examined</description>
      <channel>output</channel>
      <default>0</default>
    </integer>
  </parameters>
</executable>
