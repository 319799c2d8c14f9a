<?xml version="1.0" encoding="UTF-8"?>
<executable>
  <category>Shape Analysis.TubularShape</category>
  <title>TubularSegment</title>
  <description><![CDATA[Turns a CT volume or a label map into a clean surface that CylParam accepts: thresholding (or label selection), removal of small components, closing, the largest, inside or seeded component, a mask made unambiguous for marching cubes so the surface is one manifold, marching cubes, smoothing, decimation, and opening at both ends. Presets: colon (CT colonography lumen), bone (elongated bone, as the clavicles of the thesis) and labels (label map).]]></description>
  <version>0.1.0</version>
  <documentation-url>https://github.com/tubularshape/TubularShape#segmentation</documentation-url>
  <license>BSD 3-Clause</license>
  <contributor>The TubularShape developers</contributor>
  <acknowledgements>Preprocessing after the segmentation of elongated bones for cylindrical shape models.</acknowledgements>
  <parameters>
    <label>Input and output</label>
    <description>The image and the surface</description>
    <image>
      <name>inputVolume</name>
      <label>Input volume</label>
      <description>CT volume or label map (NRRD, NIfTI, MetaImage, a DICOM file, or a folder holding a DICOM series)</description>
      <channel>input</channel>
      <index>0</index>
    </image>
    <geometry type="model">
      <name>outputModel</name>
      <label>Output model</label>
      <description>The surface (with --candidates: the stem of one surface per threshold and of a CSV table)</description>
      <channel>output</channel>
      <index>1</index>
    </geometry>
    <string-enumeration>
      <name>preset</name>
      <longflag>preset</longflag>
      <label>Preset</label>
      <description>colon: air at most -800 HU and tagged fluid from +200 HU with the air-fluid band (electronic cleansing), the largest component inside the body, opened at its two ends; bone: at least 700 HU, 10 dilations and erosions, opened at the ends of its principal axis; labels: the --labels of a label map, closed surface</description>
      <default>colon</default>
      <element>colon</element>
      <element>bone</element>
      <element>labels</element>
    </string-enumeration>
    <integer-vector>
      <name>labels</name>
      <longflag>labels</longflag>
      <label>Labels</label>
      <description>Label values to segment (label-map input; selects the labels preset)</description>
    </integer-vector>
  </parameters>
  <parameters>
    <label>Selection</label>
    <description>Which voxels</description>
    <string>
      <name>lowerThreshold</name>
      <longflag>lowerThreshold</longflag>
      <label>Lower threshold</label>
      <description>Lowest value selected (empty: the preset's; "none": unbounded)</description>
      <default></default>
    </string>
    <string>
      <name>upperThreshold</name>
      <longflag>upperThreshold</longflag>
      <label>Upper threshold</label>
      <description>Highest value selected (empty: the preset's; "none": unbounded)</description>
      <default></default>
    </string>
    <double-vector>
      <name>candidates</name>
      <longflag>candidates</longflag>
      <label>Candidate lower thresholds</label>
      <description>Run once per lower threshold and report the results side by side (writes one surface per threshold and a CSV table)</description>
    </double-vector>
    <double-vector>
      <name>clipBox</name>
      <longflag>clipBox</longflag>
      <label>Clip box</label>
      <description>Work inside this box only: xmin,xmax,ymin,ymax,zmin,zmax in LPS millimetres</description>
    </double-vector>
    <point coordinateSystem="lps">
      <name>seed</name>
      <longflag>seed</longflag>
      <label>Seed point</label>
      <description>Keep the component at this point (e.g. a point in the colon lumen)</description>
    </point>
  </parameters>
  <parameters advanced="true">
    <label>Cleaning and surface</label>
    <description>Mask cleaning, smoothing, decimation and opening</description>
    <integer>
      <name>minimumComponentSize</name>
      <longflag>minimumComponentSize</longflag>
      <label>Minimum component size</label>
      <description>Remove components smaller than this many voxels (-1: the preset's)</description>
      <default>-1</default>
      <constraints><minimum>-1</minimum><step>1</step></constraints>
    </integer>
    <integer>
      <name>closingIterations</name>
      <longflag>closingIterations</longflag>
      <label>Closing iterations</label>
      <description>Dilations followed by as many erosions (-1: the preset's)</description>
      <default>-1</default>
      <constraints><minimum>-1</minimum><maximum>100</maximum><step>1</step></constraints>
    </integer>
    <string-enumeration>
      <name>component</name>
      <longflag>component</longflag>
      <label>Component</label>
      <description>Which component to keep: largest, inside (the largest not touching the image border), seed, or all</description>
      <default>preset</default>
      <element>preset</element>
      <element>largest</element>
      <element>inside</element>
      <element>seed</element>
      <element>all</element>
    </string-enumeration>
    <string-enumeration>
      <name>cavities</name>
      <longflag>cavities</longflag>
      <label>Cavities</label>
      <description>fill: fill holes inside the object so that it has one surface; keep: extract them too</description>
      <default>preset</default>
      <element>preset</element>
      <element>fill</element>
      <element>keep</element>
    </string-enumeration>
    <string-enumeration>
      <name>manifoldRepair</name>
      <longflag>manifoldRepair</longflag>
      <label>Diagonal contacts</label>
      <description>Parts that touch only along a voxel edge or corner are joined (fill) or separated (carve)</description>
      <default>preset</default>
      <element>preset</element>
      <element>fill</element>
      <element>carve</element>
    </string-enumeration>
    <string>
      <name>taggedFluid</name>
      <longflag>taggedFluid</longflag>
      <label>Tagged fluid (HU)</label>
      <description>Electronic cleansing: fluid tagged by oral contrast, from this value (HU), joins the lumen together with the band between air and fluid; none turns it off; preset: the preset's (colon: 200)</description>
      <default>preset</default>
    </string>
    <double>
      <name>segmentMinimumVolume</name>
      <longflag>segmentMinimumVolume</longflag>
      <label>Segments from (mL)</label>
      <description>A colon collapsed in places falls into segments: with the inside component, every segment of at least this volume is kept, opened at its two ends and ordered along the colon (cell array Segment); 0 keeps the largest only; -1: the preset's (colon: 20 mL)</description>
      <default>-1</default>
      <constraints><minimum>-1</minimum><maximum>1000000</maximum><step>1</step></constraints>
    </double>
    <boolean>
      <name>noRepair</name>
      <longflag>noRepair</longflag>
      <label>Do not repair handles</label>
      <description>Refuse a surface with handles when it is to be opened (by default each handle is cut where it is narrowest and closed first)</description>
      <default>false</default>
    </boolean>
    <double>
      <name>smoothing</name>
      <longflag>smoothing</longflag>
      <label>Smoothing</label>
      <description>Smoothing factor from 0 (none) to 1, as 3D Slicer's (-1: the preset's)</description>
      <default>-1</default>
      <constraints><minimum>-1</minimum><maximum>1</maximum><step>0.1</step></constraints>
    </double>
    <integer>
      <name>targetTriangles</name>
      <longflag>targetTriangles</longflag>
      <label>Target triangles</label>
      <description>Decimate towards this many triangles, keeping the topology (0: no decimation)</description>
      <default>0</default>
      <constraints><minimum>0</minimum><step>1</step></constraints>
    </integer>
    <string-enumeration>
      <name>opening</name>
      <longflag>opening</longflag>
      <label>Opening</label>
      <description>none: closed surface; ends: at the two points farthest apart along the object (a tube's ends); axis: at the ends of the principal axis; points: at the two --openingPoint</description>
      <default>preset</default>
      <element>preset</element>
      <element>none</element>
      <element>ends</element>
      <element>axis</element>
      <element>points</element>
    </string-enumeration>
    <point multiple="true" coordinateSystem="lps">
      <name>openingPoints</name>
      <longflag>openingPoint</longflag>
      <label>Opening points</label>
      <description>Centres of the two openings (give the flag twice)</description>
    </point>
    <double>
      <name>openingRadius</name>
      <longflag>openingRadius</longflag>
      <label>Opening radius</label>
      <description>Geodesic radius of each opening in mm (0: from the surface's size)</description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>1000</maximum><step>0.5</step></constraints>
    </double>
  </parameters>
  <parameters>
    <label>Results</label>
    <description>Figures of the surface</description>
    <integer>
      <name>triangles</name>
      <label>Triangles</label>
      <channel>output</channel>
      <description>Triangles of the surface</description>
    </integer>
    <integer>
      <name>boundaries</name>
      <label>Boundaries</label>
      <channel>output</channel>
      <description>Boundary loops of the surface (2 for an opened tube)</description>
    </integer>
    <integer>
      <name>genus</name>
      <label>Genus</label>
      <channel>output</channel>
      <description>Handles of the surface (-1 when it has several parts)</description>
    </integer>
    <integer>
      <name>segments</name>
      <label>Segments</label>
      <channel>output</channel>
      <description>Segments of a colon that collapsed in places, in colon order (0 when it is one)</description>
    </integer>
    <string>
      <name>segmentGaps</name>
      <label>Gaps between segments (mm)</label>
      <channel>output</channel>
      <description>The gap from each segment's second end to the next segment's first end, mm, separated by commas</description>
    </string>
  </parameters>
</executable>
