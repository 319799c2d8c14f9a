<?xml version="1.0" encoding="UTF-8"?>
<executable>
  <category>Shape Analysis.TubularShape</category>
  <title>TubularSSM</title>
  <description><![CDATA[Builds a statistical shape model of tube-like anatomy (a bone opened at both ends, a vessel, an airway) from a folder of segmentations, one subject per file: label maps or CT volumes (.nrrd .nii .nii.gz .mha .mhd), DICOM series folders, or surfaces (.vtk .vtp .stl .ply .obj). Each subject is segmented, repaired when its surface has small handles, opened at both ends and parameterized onto a cylinder; the correspondence is then optimized by minimum description length (rigid alignment, then B-spline reparameterizations on three levels). The output folder holds model.vtp (the mean with one point array per mode), scores.csv, the subjects sampled at the model's landmarks (corresponded/), the same after each stage (stages/), the prepared surfaces (subjects/) and summary.json. Exit status: 0 when every subject was modelled, 1 when some were skipped, 2 or more when no model was written.]]></description>
  <version>0.1.0</version>
  <documentation-url>https://github.com/tubularshape/TubularShape#tubularssm</documentation-url>
  <license>BSD 3-Clause</license>
  <contributor>The TubularShape developers</contributor>
  <acknowledgements>Methods after the minimum-description-length correspondence of cylindrical surfaces with B-spline reparameterizations.</acknowledgements>
  <parameters>
    <label>Input and output</label>
    <description>The population and where the model goes</description>
    <directory>
      <name>inputFolder</name>
      <label>Segmentations folder</label>
      <description>One subject per file: label maps, CT volumes, DICOM series sub-folders or surfaces; the file name without extension is the subject's id</description>
      <channel>input</channel>
      <index>0</index>
    </directory>
    <directory>
      <name>outputFolder</name>
      <label>Model folder</label>
      <description>A new or empty folder, or one this module wrote before (its cache of prepared subjects is reused)</description>
      <channel>output</channel>
      <index>1</index>
    </directory>
    <file fileExtensions=".csv,.tsv">
      <name>subjectTable</name>
      <longflag>subjectTable</longflag>
      <label>Subject table</label>
      <description>CSV or TSV with a column id and optionally side (L/R: left subjects are mirrored for modelling), group, pair, age, first_end and second_end (LPS points where the tube ends or the bone is opened). Default: subjects.csv in the segmentations folder, when present</description>
      <channel>input</channel>
    </file>
  </parameters>
  <parameters>
    <label>Correspondence</label>
    <description>The optimization by description length</description>
    <integer>
      <name>levels</name>
      <longflag>levels</longflag>
      <label>Levels</label>
      <description>Non-rigid resolution levels (0: the rigid correspondence only)</description>
      <default>3</default>
      <constraints><minimum>0</minimum><maximum>5</maximum><step>1</step></constraints>
    </integer>
    <integer>
      <name>landmarks</name>
      <longflag>landmarks</longflag>
      <label>Landmarks at level 1</label>
      <description>Landmarks for the shape covariance at the first level, times 4 at each further level (250: 250, 1000, 4000)</description>
      <default>250</default>
      <constraints><minimum>16</minimum><maximum>100000</maximum><step>1</step></constraints>
    </integer>
    <double>
      <name>regularization</name>
      <longflag>regularization</longflag>
      <label>Regularization</label>
      <description>Weight of the reparameterizations' Dirichlet energy (alpha_rho)</description>
      <default>0.2</default>
      <constraints><minimum>0</minimum><maximum>1000000</maximum><step>0.05</step></constraints>
    </double>
    <double>
      <name>cutoff</name>
      <longflag>cutoff</longflag>
      <label>Noise variance (mm^2)</label>
      <description>Variance per landmark below which a mode counts as noise in the description length</description>
      <default>0.01</default>
      <constraints><minimum>0.000000000001</minimum><maximum>1000000</maximum><step>0.01</step></constraints>
    </double>
    <boolean>
      <name>scaling</name>
      <longflag>scaling</longflag>
      <label>Procrustes scaling</label>
      <description>Model shape without size: each subject is scaled about its centroid to the mean centroid size before the modes are computed (its centroid size is kept in scores.csv and summary.json; corresponded/ keeps true size)</description>
      <default>false</default>
    </boolean>
    <boolean>
      <name>noUniformSampling</name>
      <longflag>noUniformSampling</longflag>
      <label>No uniform sampling</label>
      <description>Leave out the global reparameterization that spreads the landmarks evenly over the mean</description>
      <default>false</default>
    </boolean>
    <integer>
      <name>maxIterations</name>
      <longflag>maxIterations</longflag>
      <label>Iterations per stage</label>
      <description>Upper bound on the L-BFGS iterations of each stage (the levels seldom reach their gradient tolerance; more iterations lower the description length further at proportional cost)</description>
      <default>1000</default>
      <constraints><minimum>1</minimum><maximum>100000</maximum><step>1</step></constraints>
    </integer>
  </parameters>
  <parameters advanced="true">
    <label>Preparation</label>
    <description>How each subject becomes a parameterized tube</description>
    <string-enumeration>
      <name>method</name>
      <longflag>method</longflag>
      <label>Parameterization</label>
      <description>stretch: balances angle and area distortion; conformal: angle-preserving, faster</description>
      <default>stretch</default>
      <element>stretch</element>
      <element>conformal</element>
    </string-enumeration>
    <string-enumeration>
      <name>inputKind</name>
      <longflag>inputKind</longflag>
      <label>Images are</label>
      <description>auto: integer images with values 0..255 are label maps, others CT</description>
      <default>auto</default>
      <element>auto</element>
      <element>labelmap</element>
      <element>ct</element>
    </string-enumeration>
    <integer>
      <name>label</name>
      <longflag>label</longflag>
      <label>Label value</label>
      <description>The label of the structure in label maps (0: the label with the most voxels)</description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>65535</maximum><step>1</step></constraints>
    </integer>
    <double>
      <name>threshold</name>
      <longflag>threshold</longflag>
      <label>Bone threshold (HU)</label>
      <description>Lower threshold for CT volumes (the bone preset of the segmentation)</description>
      <default>700</default>
      <constraints><minimum>-3000</minimum><maximum>30000</maximum><step>10</step></constraints>
    </double>
    <double>
      <name>openingRadius</name>
      <longflag>openingRadius</longflag>
      <label>Opening radius (mm)</label>
      <description>Geodesic radius (mm) of the disc removed at each end of a closed surface (0: automatic, as small as the map allows: 1 % of the length and at least two mean edge lengths); what each subject lost (area, depth) is in summary.json</description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>1000</maximum><step>0.5</step></constraints>
    </double>
    <double>
      <name>repairResolution</name>
      <longflag>repairResolution</longflag>
      <label>Repair voxel size (mm)</label>
      <description>Voxel size for repairing closed surfaces with handles (0: a tenth of the smallest extent, at most 0.5 mm)</description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>100</maximum><step>0.1</step></constraints>
    </double>
    <integer>
      <name>threads</name>
      <longflag>threads</longflag>
      <label>Threads</label>
      <description>Threads for the subjects and the objective (0: all cores)</description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>1024</maximum><step>1</step></constraints>
    </integer>
  </parameters>
  <parameters>
    <label>Results</label>
    <description>What the run produced</description>
    <integer>
      <name>subjectsModelled</name>
      <label>Subjects modelled</label>
      <description>Subjects in the model</description>
      <channel>output</channel>
      <default>0</default>
    </integer>
    <integer>
      <name>subjectsSkipped</name>
      <label>Subjects skipped</label>
      <description>Subjects that could not be prepared (see summary.json)</description>
      <channel>output</channel>
      <default>0</default>
    </integer>
    <string>
      <name>skippedSubjects</name>
      <label>Skipped subjects</label>
      <description>Each skipped subject and why, separated by semicolons</description>
      <channel>output</channel>
      <default></default>
    </string>
    <double>
      <name>descriptionLength</name>
      <label>Description length</label>
      <description>Description length of the final model</description>
      <channel>output</channel>
      <default>0</default>
    </double>
    <integer>
      <name>subjectsRepaired</name>
      <label>Subjects repaired</label>
      <description>Subjects whose surface had handles or touching sheets and was repaired (how and how far is in summary.json)</description>
      <channel>output</channel>
      <default>0</default>
    </integer>
    <boolean>
      <name>converged</name>
      <label>Converged</label>
      <description>False when a stage of the optimization stopped at its iteration limit (a larger maxIterations may lower the description length further)</description>
      <channel>output</channel>
      <default>true</default>
    </boolean>
    <string>
      <name>runSummary</name>
      <label>Summary</label>
      <description>One line: subjects modelled, repaired, skipped, stages that stopped at their iteration limit</description>
      <channel>output</channel>
      <default></default>
    </string>
  </parameters>
</executable>
