<?xml version="1.0" encoding="UTF-8"?>
<executable>
  <category>Shape Analysis.TubularShape</category>
  <title>ColonRegistration</title>
  <description><![CDATA[Prone-supine registration of two CT colonography scans of one colon, on their cylindrical maps: haustral folds, teniae and polyps as images of the flat domain, aligned along and around the colon at once (the patient turned over, either end first), then refined by a smooth one-to-one B-spline map periodic in the angle. Finds the source points again on the target surface; writes the flat models with the correspondence, a picture of both walls with the matched folds and points, and what the registration found (axial and angular offsets, mean residual, a poor-match flag for colons that share no structure).]]></description>
  <version>0.1.0</version>
  <documentation-url>https://github.com/tubularshape/TubularShape#prone-supine-registration</documentation-url>
  <license>BSD 3-Clause</license>
  <contributor>The TubularShape developers</contributor>
  <acknowledgements>Haustral folds as a barcode matched by dynamic time warping, after the prone-supine registration literature (Acar et al. 2001; Boone et al. 2013 report median errors of 12 mm).</acknowledgements>
  <parameters>
    <label>Input and output</label>
    <description>The two scans and the points to find again</description>
    <geometry type="model">
      <name>sourceModel</name>
      <label>Source colon</label>
      <description>The scan the points lie on: a colon surface (TubularSegment's) or a model parameterized by CylParam</description>
      <channel>input</channel>
      <index>0</index>
    </geometry>
    <geometry type="model">
      <name>targetModel</name>
      <label>Target colon</label>
      <description>The other scan of the same colon</description>
      <channel>input</channel>
      <index>1</index>
    </geometry>
    <pointfile type="point" fileExtensions=".mrk.json">
      <name>sourcePoints</name>
      <label>Source points</label>
      <description>Points on the source colon (findings, polyp candidates) to find again on the target</description>
      <channel>input</channel>
      <index>2</index>
    </pointfile>
    <pointfile type="point" fileExtensions=".mrk.json">
      <name>targetPoints</name>
      <label>Target points</label>
      <description>The source points on the target surface: same order, labels and descriptions; "uncertain: ..." added to a point's description where the map cannot know (beyond an end of either scan, or off the source surface)</description>
      <channel>output</channel>
      <index>3</index>
    </pointfile>
    <geometry type="model">
      <name>sourceFlatModel</name>
      <longflag>sourceFlatModel</longflag>
      <label>Source flat model</label>
      <description>The source unfolded (as VirtualDissection writes it) with the correspondence per vertex: TargetFlatCoordinates (the target flat model's angle and axial coordinates), TargetSurfacePosition (RAS mm) and RegistrationInside (1 where both scans hold the wall)</description>
      <channel>output</channel>
    </geometry>
    <geometry type="model">
      <name>targetFlatModel</name>
      <longflag>targetFlatModel</longflag>
      <label>Target flat model</label>
      <description>The target unfolded</description>
      <channel>output</channel>
    </geometry>
    <file fileExtensions=".png">
      <name>registrationImage</name>
      <longflag>registrationImage</longflag>
      <label>Registration image</label>
      <description>Both walls side by side (the source on the left; the angle across, the length down), lines between matched folds, each point a coloured ring in both (grey when uncertain). PNG; needs no display</description>
      <channel>output</channel>
    </file>
  </parameters>
  <parameters>
    <label>Registration</label>
    <description>How the colons are mapped</description>
    <string-enumeration>
      <name>method</name>
      <longflag>method</longflag>
      <label>Parameterization method</label>
      <description>For a plain surface: how it is mapped onto a cylinder first (stretch: the stretch-minimizing method, the better for a colon; conformal: the fast linear one). A model parameterized by CylParam keeps its map</description>
      <default>stretch</default>
      <element>stretch</element>
      <element>conformal</element>
    </string-enumeration>
    <integer>
      <name>levels</name>
      <longflag>levels</longflag>
      <label>Refinement levels</label>
      <description>Levels of the B-spline refinement after the coarse alignment (0: the coarse alignment alone)</description>
      <default>3</default>
      <constraints><minimum>0</minimum><maximum>5</maximum><step>1</step></constraints>
    </integer>
    <integer>
      <name>sourceSegment</name>
      <longflag>sourceSegment</longflag>
      <label>Source segment</label>
      <description>For a surface of several segments (a colon collapsed in places, cell array Segment): the one to register; 0 for a surface of one</description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>1000000</maximum><step>1</step></constraints>
    </integer>
    <integer>
      <name>targetSegment</name>
      <longflag>targetSegment</longflag>
      <label>Target segment</label>
      <description>The same for the target</description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>1000000</maximum><step>1</step></constraints>
    </integer>
  </parameters>
  <parameters>
    <label>Results</label>
    <description>What the registration found</description>
    <double>
      <name>axialOffset</name>
      <label>Axial offset (mm)</label>
      <description>Where the source's first end lies along the target's centreline</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <double>
      <name>angularOffset</name>
      <label>Angular offset (degrees)</label>
      <description>The mean turn from the source's angle to the target's</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <double>
      <name>twistRange</name>
      <label>Twist (degrees)</label>
      <description>How much the turn changes along the colon</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <double>
      <name>meanResidual</name>
      <label>Mean residual (mm)</label>
      <description>The registered walls' mean difference in distance from the centreline</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <double>
      <name>correlation</name>
      <label>Correlation</label>
      <description>The registered wall images' correlation</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <boolean>
      <name>poorMatch</name>
      <label>Poor match</label>
      <description>The two walls share too little structure (two unrelated colons): the mapped points are not to be trusted</description>
      <channel>output</channel>
      <default>false</default>
    </boolean>
    <boolean>
      <name>reversed</name>
      <label>Reversed</label>
      <description>The target's first end is the source's last</description>
      <channel>output</channel>
      <default>false</default>
    </boolean>
    <integer>
      <name>uncertainPoints</name>
      <label>Uncertain points</label>
      <description>How many points were mapped where the map cannot know</description>
      <channel>output</channel>
      <default>0</default>
    </integer>
  </parameters>
</executable>
