<?xml version="1.0" encoding="UTF-8"?>
<executable>
  <category>Shape Analysis.TubularShape</category>
  <title>VirtualDissection</title>
  <description><![CDATA[Unfolds a colon (or any tube) to a flat dissection view: the surface is cut along its angle-0 line and laid out on the 2 pi x h rectangle of its cylindrical parameterization, shaded as seen from the centreline. Writes the flat model, a rendered flat view, the centreline, and answers where a pixel of the flat view lies in 3D (and the reverse).]]></description>
  <version>0.1.0</version>
  <documentation-url>https://github.com/tubularshape/TubularShape#virtualdissection</documentation-url>
  <license>BSD 3-Clause</license>
  <contributor>The TubularShape developers</contributor>
  <acknowledgements>Methods after the virtual colon flattening by stretch-minimizing cylindrical parameterization.</acknowledgements>
  <parameters>
    <label>Input and output</label>
    <description>The surfaces</description>
    <geometry type="model">
      <name>inputModel</name>
      <label>Colon model</label>
      <description>A tube-shaped surface, already parameterized (CylParam output) or to be parameterized here</description>
      <channel>input</channel>
      <index>0</index>
    </geometry>
    <geometry type="model">
      <name>flatModel</name>
      <label>Flat model</label>
      <description>The unfolded rectangle with centreline-view normals, the surface position of every vertex and the input's cell arrays</description>
      <channel>output</channel>
      <index>1</index>
    </geometry>
    <file fileExtensions=".png">
      <name>flatImage</name>
      <longflag>flatImage</longflag>
      <label>Flat view image</label>
      <description>The rendered flat view (PNG; needs a display)</description>
      <channel>output</channel>
    </file>
    <pointfile type="curve" fileExtensions=".mrk.json">
      <name>centerline</name>
      <longflag>centerline</longflag>
      <label>Centreline</label>
      <description>The centreline as a Slicer markups curve, its points evenly spaced in the axial coordinate from the first end</description>
      <channel>output</channel>
    </pointfile>
    <geometry type="model">
      <name>centerlineModel</name>
      <longflag>centerlineModel</longflag>
      <label>Centreline polyline</label>
      <description>The centreline as a polyline model</description>
      <channel>output</channel>
    </geometry>
  </parameters>
  <parameters>
    <label>Flattening</label>
    <description>Parameterization and view</description>
    <string-enumeration>
      <name>method</name>
      <longflag>method</longflag>
      <flag>m</flag>
      <label>Method</label>
      <description>Parameterization for a model without cylindrical coordinates: stretch keeps polyps visible, conformal preserves angles; none refuses such a model</description>
      <default>stretch</default>
      <element>stretch</element>
      <element>conformal</element>
      <element>haker</element>
      <element>none</element>
    </string-enumeration>
    <boolean>
      <name>millimetres</name>
      <longflag>millimetres</longflag>
      <label>Flat model in millimetres</label>
            <description>Scale the flat model uniformly to millimetres (sqrt of surface area over 2 pi h)</description>
      <default>false</default>
    </boolean>
    <integer>
      <name>strips</name>
      <longflag>strips</longflag>
      <label>Strips</label>
      <description>Show one segment in this many strips of equal length side by side, so that a long colon fills a landscape view (1: one rectangle; 0: as many as fill a 16:10 view best). A surface of several segments shows one strip per segment.</description>
      <default>1</default>
      <constraints><minimum>0</minimum><maximum>12</maximum><step>1</step></constraints>
    </integer>
    <double>
      <name>stripOverlap</name>
      <longflag>stripOverlap</longflag>
      <label>Strip overlap (mm)</label>
      <description>How far neighbouring strips overlap, so that a lesion on a strip's end is seen whole on the next</description>
      <default>15</default>
      <constraints><minimum>0</minimum><maximum>1000</maximum><step>1</step></constraints>
    </double>
    <integer>
      <name>imageWidth</name>
      <longflag>imageWidth</longflag>
      <label>Image width</label>
      <description>Width of the flat view in pixels (0: from the height and the aspect)</description>
      <default>512</default>
      
      <constraints><minimum>0</minimum><maximum>16384</maximum><step>1</step></constraints>
      
    </integer>
    <integer>
      <name>imageHeight</name>
      <longflag>imageHeight</longflag>
      <label>Image height</label>
      <description>Height of the flat view in pixels (0: from the width and the aspect)</description>
      <default>0</default>
      
      <constraints><minimum>0</minimum><maximum>16384</maximum><step>1</step></constraints>
      
    </integer>
    <string>
      <name>overlay</name>
      <longflag>overlay</longflag>
      <label>Overlay</label>
      <description>Colour the flat view by this cell or point array (for example DistortionArea, DistortionAngle, or a p-value map)</description>
      <default></default>
    </string>
  </parameters>
  <parameters>
    <label>Navigation</label>
    <description>From the flat view to 3D and back</description>
    <integer-vector>
      <name>queryPixel</name>
      <longflag>query-pixel</longflag>
      <label>Query pixel</label>
      <description>Pixel X,Y of the flat view (from its top-left corner) to locate in 3D</description>
      <constraints><minimum>0</minimum><step>1</step></constraints>
    </integer-vector>
    <point coordinateSystem="lps">
      <name>queryPoint</name>
      <longflag>query-point</longflag>
      <label>Query point</label>
      <description>A 3D point to locate in the flat view</description>
    </point>
    <file fileExtensions=".png">
      <name>cameraImage</name>
      <longflag>cameraImage</longflag>
      <label>Camera view image</label>
      <description>The surface seen by the camera of the query (PNG; needs a display)</description>
      <channel>output</channel>
    </file>
  </parameters>
  <parameters advanced="true">
    <label>Closed surfaces</label>
    <description>Opening a closed colon at both ends</description>
    <boolean>
      <name>openEnds</name>
      <longflag>openEnds</longflag>
      <label>Open ends</label>
      <description>Open a closed surface at both ends (after any repair) by removing a small disc at each</description>
      <default>false</default>
    </boolean>
    <double>
      <name>openingRadius</name>
      <longflag>openingRadius</longflag>
      <label>Opening radius (mm)</label>
      <description>Radius of each removed disc (mm); 0 chooses the smallest the map needs: 1 % of the length, and at least two mean edge lengths</description>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>1000</maximum>
        <step>0.5</step>
      </constraints>
    </double>
    <point multiple="true" coordinateSystem="lps">
      <name>openingPoints</name>
      <longflag>openingPoint</longflag>
      <label>Opening points</label>
      <description>Centres of the two openings, the colon's two ends (default: the ends of the principal axis, which a winding colon rarely has there)</description>
    </point>
  </parameters>
  <parameters advanced="true">
    <label>Segments</label>
    <description>A colon that collapsed in places falls into segments</description>
    <integer>
      <name>segment</name>
      <longflag>segment</longflag>
      <label>Segment</label>
      <description>For a surface of several segments (cell array Segment, as the colon preset of the segmentation writes them in colon order): the one to take, 1, 2, ...; 0 takes them all, each unfolded on its own and laid out in its own strip, side by side in colon order in one flat model (its strip table FlatStrips, cell array Strip)</description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>1000000</maximum><step>1</step></constraints>
    </integer>
  </parameters>
  <parameters advanced="true">
    <label>Repair</label>
    <description>Mending the handles and touching sheets a segmentation leaves</description>
    <boolean>
      <name>noRepair</name>
      <longflag>noRepair</longflag>
      <label>Do not repair</label>
      <description>Refuse a surface with handles or touching sheets instead of repairing it (by default it is voxelized and extracted again, before it is opened)</description>
      <default>false</default>
    </boolean>
    <double>
      <name>repairVoxelSize</name>
      <longflag>repairVoxelSize</longflag>
      <label>Repair voxel size (mm)</label>
      <description>Voxel size of the repair; 0 chooses a tenth of the surface's smallest extent, at most 0.5 mm</description>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>10</maximum>
        <step>0.1</step>
      </constraints>
    </double>
  </parameters>
  <parameters>
    <label>Results</label>
    <description>Answers of the query; 3D values in RAS millimetres</description>
    <double>
      <name>cylinderLength</name>
      <label>Cylinder length h</label>
      <description>Height of the flat rectangle in parameter units</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <string>
      <name>surfacePointRAS</name>
      <label>Surface point (RAS mm)</label>
      <description>The 3D surface point of the query</description>
      <channel>output</channel>
    </string>
    <string>
      <name>centerlinePointRAS</name>
      <label>Centreline point (RAS mm)</label>
      <description>The centreline point at the query's axial coordinate</description>
      <channel>output</channel>
    </string>
    <string>
      <name>cameraPositionRAS</name>
      <label>Camera position (RAS mm)</label>
      <description>Where the camera stands</description>
      <channel>output</channel>
    </string>
    <string>
      <name>cameraFocalPointRAS</name>
      <label>Camera focal point (RAS mm)</label>
      <description>What the camera looks at</description>
      <channel>output</channel>
    </string>
    <string>
      <name>cameraViewUpRAS</name>
      <label>Camera view up (RAS)</label>
      <description>The camera's up direction</description>
      <channel>output</channel>
    </string>
    <boolean>
      <name>cameraFallback</name>
      <label>Camera on the inward normal</label>
      <description>True when the centreline point does not see the target and the camera stands on its inward normal</description>
      <channel>output</channel>
      <default>false</default>
    </boolean>
    <string>
      <name>pointPixel</name>
      <label>Pixel of the query point</label>
      <description>X,Y of the flat view pixel that shows the query point</description>
      <channel>output</channel>
    </string>
    <boolean>
      <name>repaired</name>
      <label>Repaired</label>
      <description>Whether the surface was repaired (handles or touching sheets mended)</description>
      <channel>output</channel>
      <default>false</default>
    </boolean>
    <string>
      <name>repairDefect</name>
      <label>Defect repaired</label>
      <description>What the repair mended, and where the handles were (RAS mm)</description>
      <channel>output</channel>
      <default></default>
    </string>
    <double>
      <name>repairMeanDistance</name>
      <label>Repair mean distance (mm)</label>
      <description>Mean distance of the repaired surface from the input</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <double>
      <name>repairMaxDistance</name>
      <label>Repair largest distance (mm)</label>
      <description>Largest distance of the repaired surface from the input</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <double>
      <name>highDistortionFraction</name>
      <label>Wall not to scale</label>
      <description>Fraction of the wall's area whose area distortion exceeds 2 (an area changed more than 3.7 times)</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <string>
      <name>distortionWarning</name>
      <label>Distortion warning</label>
      <description>Where the flat view is not to scale (empty when under 1 % of the wall)</description>
      <channel>output</channel>
      <default></default>
    </string>
    <integer>
      <name>segments</name>
      <label>Segments</label>
      <description>How many segments were unfolded (each in its own strip)</description>
      <channel>output</channel>
      <default>0</default>
    </integer>
    <string>
      <name>segmentLengths</name>
      <label>Segment lengths</label>
      <description>Each segment's length along its centreline (mm), in colon order</description>
      <channel>output</channel>
      <default></default>
    </string>
    <string>
      <name>segmentGaps</name>
      <label>Gaps between segments</label>
      <description>The distance (mm) from each segment's second end to the next one's first end: where the colon collapsed and was not seen</description>
      <channel>output</channel>
      <default></default>
    </string>
  </parameters>
</executable>
