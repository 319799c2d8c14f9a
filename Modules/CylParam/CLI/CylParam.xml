<?xml version="1.0" encoding="UTF-8"?>
<executable>
  <category>Shape Analysis.TubularShape</category>
  <title>CylParam</title>
  <description><![CDATA[Maps a tube-shaped surface (colon, vessel, trachea, or an elongated bone opened at both ends) onto a cylinder of optimal length. The output model carries the cylindrical coordinates (angle, axial) as a point array, the length of the cylinder and the method in its field data, and the Dirichlet, stretch, area and angle distortions as cell arrays.]]></description>
  <version>0.1.0</version>
  <documentation-url>https://github.com/tubularshape/TubularShape#cylparam</documentation-url>
  <license>BSD 3-Clause</license>
  <contributor>The TubularShape developers</contributor>
  <acknowledgements>Methods after the cylindrical parameterization of tubular surfaces by conformal and stretch-minimizing maps.</acknowledgements>
  <parameters>
    <label>Input and output</label>
    <description>The surfaces</description>
    <geometry type="model">
      <name>inputModel</name>
      <label>Input model</label>
      <description>Surface of cylindrical topology (two boundaries, no handles), or a closed genus-0 surface with Open ends</description>
      <channel>input</channel>
      <index>0</index>
    </geometry>
    <geometry type="model">
      <name>outputModel</name>
      <label>Parameterized model</label>
      <description>The surface with its cylindrical coordinates and distortion arrays</description>
      <channel>output</channel>
      <index>1</index>
    </geometry>
    <geometry type="model">
      <name>displayModel</name>
      <longflag>displayModel</longflag>
      <label>Display model</label>
      <description>Optional copy with texture coordinates (seam vertices duplicated) to show iso-parametric lines with a stripe texture</description>
      <channel>output</channel>
    </geometry>
  </parameters>
  <parameters>
    <label>Parameterization</label>
    <description>Method and landmarks</description>
    <string-enumeration>
      <name>method</name>
      <longflag>method</longflag>
      <flag>m</flag>
      <label>Method</label>
      <description>stretch: balances angle and area distortion (progressive stretch minimization); conformal: angle-preserving map in one linear solve; haker: the reference conformal method of Haker et al.</description>
      <default>stretch</default>
      <element>stretch</element>
      <element>conformal</element>
      <element>haker</element>
    </string-enumeration>
    <point coordinateSystem="lps">
      <name>firstEndPoint</name>
      <longflag>firstEndPoint</longflag>
      <label>Point near the first end</label>
      <description>The boundary nearest this point gets axial coordinate 0 (default: the inferior end)</description>
    </point>
    <boolean>
      <name>allowFlippedTriangles</name>
      <longflag>allowFlippedTriangles</longflag>
      <label>Allow flipped triangles</label>
      <description>Keep a map that reverses triangles (not one-to-one there); without this such a map is a failure</description>
      <default>false</default>
    </boolean>
    <integer-vector>
      <name>pinVertices</name>
      <longflag>pinVertices</longflag>
      <label>Pinned vertices</label>
      <description>Vertex ids of the input held at given positions (conformal method)</description>
      <constraints><minimum>0</minimum><step>1</step></constraints>
    </integer-vector>
    <double-vector>
      <name>pinPositions</name>
      <longflag>pinPositions</longflag>
      <label>Pinned positions</label>
      <description>Angle (radians) and axial coordinate of each pinned vertex, in pairs</description>
    </double-vector>
  </parameters>
  <parameters advanced="true">
    <label>Closed surfaces</label>
    <description>Opening a closed surface at both ends</description>
    <boolean>
      <name>openEnds</name>
      <longflag>openEnds</longflag>
      <label>Open ends</label>
      <description>Open a closed genus-0 surface by removing a small disc at each end</description>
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
      <description>Centres of the two openings (default: the ends of the principal axis)</description>
    </point>
  </parameters>
  <parameters advanced="true">
    <label>Segments</label>
    <description>A colon that collapsed in places falls into segments</description>
    <integer>
      <name>segment</name>
      <longflag>segment</longflag>
      <label>Segment</label>
      <description>For a surface of several segments (cell array Segment, as the colon preset of the segmentation writes them in colon order): the one to take, 1, 2, ...; 0 takes the whole surface</description>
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
    <description>Figures of the map</description>
    <double>
      <name>cylinderLength</name>
      <label>Cylinder length h</label>
      <description>Length of the unit-radius cylinder</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <double>
      <name>distortionDirichlet</name>
      <label>Dirichlet energy</label>
      <description>Area-weighted Dirichlet distortion (1 = none)</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <double>
      <name>distortionStretch</name>
      <label>Stretch</label>
      <description>Area-weighted symmetric stretch (1 = isometry)</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <double>
      <name>distortionArea</name>
      <label>Area distortion</label>
      <description>Area-weighted area distortion (1 = none)</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <double>
      <name>distortionAngle</name>
      <label>Angle distortion</label>
      <description>Area-weighted angle distortion (1 = conformal)</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <integer>
      <name>flippedTriangles</name>
      <label>Flipped triangles</label>
      <description>Triangles reversed on the cylinder (a valid map has none)</description>
      <channel>output</channel>
      <default>0</default>
    </integer>
    <integer>
      <name>flippedEars</name>
      <label>Ears flipped</label>
      <description>Boundary triangles whose interior edge was flipped before mapping</description>
      <channel>output</channel>
      <default>0</default>
    </integer>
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
  </parameters>
</executable>
