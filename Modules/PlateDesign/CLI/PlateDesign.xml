<?xml version="1.0" encoding="UTF-8"?>
<executable>
  <category>Shape Analysis.TubularShape</category>
  <title>PlateDesign</title>
  <description><![CDATA[Derives a small set of fracture-fixation plate shapes that fit a whole population, from a TubularSSM model folder and a region of contact (ROC) on its mean bone: a box in the parameter domain, a closed markups curve drawn on the mean, or a point array mask of model.vtp. The ROC is carried to every subject by the correspondence, the subjects' ROCs are aligned rigidly (no scaling: plates come in sizes) and clustered by k-means for 1 to maxPlates plates. The output folder holds clusters.csv (the cluster of each subject for the chosen plate count), fit.csv (the k-means objective and the fitting errors E50, E90, E100 in mm for each plate count), subject-fit.csv (each subject's errors and the fraction of its ROC within 1 and 2 mm of its plate), the plate templates (plate-k.vtp, plates.vtp), printable solid plates (solid-k.stl, mm), pictures and index.html.]]></description>
  <version>0.1.0</version>
  <documentation-url>https://github.com/tubularshape/TubularShape#platedesign</documentation-url>
  <license>BSD 3-Clause</license>
  <contributor>The TubularShape developers</contributor>
  <acknowledgements>Methods after the statistical shape-template generation for clavicle fixation plates (k-means of regions of contact mapped through an MDL correspondence).</acknowledgements>
  <parameters>
    <label>Input and output</label>
    <description>The shape model and where the plates go</description>
    <directory>
      <name>modelFolder</name>
      <label>Model folder</label>
      <description>The output folder of a TubularSSM run (model.vtp, corresponded/)</description>
      <channel>input</channel>
      <index>0</index>
    </directory>
    <directory>
      <name>outputFolder</name>
      <label>Plates folder</label>
      <description>A new or empty folder, or one PlateDesign wrote before (then replaced when the run succeeds)</description>
      <channel>output</channel>
      <index>1</index>
    </directory>
  </parameters>
  <parameters>
    <label>Region of contact</label>
    <description>Where the plate touches the mean bone; give one of the three</description>
    <string>
      <name>regionBox</name>
      <longflag>regionBox</longflag>
      <label>Box in the parameter domain</label>
      <description>angle0,angle1,axial0,axial1 on the model's flat map: angles in radians (angle0 greater than angle1 wraps across the seam), axial positions as fractions of the length (0 at the model's first end, 1 at its second). Which end is axial 0 and where angle 0 faces on the mean (anatomical directions of the model frame) are printed by this command and drawn on the analysis report's flat maps (tubular ssm analyze)</description>
      <default></default>
    </string>
    <string>
      <name>regionMask</name>
      <longflag>regionMask</longflag>
      <label>Mask array</label>
      <description>A point array of model.vtp; landmarks where it is not zero are in the region</description>
      <default></default>
    </string>
    <pointfile type="curve" fileExtensions=".mrk.json">
      <name>regionCurve</name>
      <longflag>regionCurve</longflag>
      <label>Curve around the region</label>
      <description>A closed markups curve drawn on the mean (.mrk.json); the landmarks inside it form the region</description>
      <channel>input</channel>
    </pointfile>
  </parameters>
  <parameters>
    <label>Plates</label>
    <description>How many plates, and their solid form</description>
    <integer>
      <name>plates</name>
      <longflag>plates</longflag>
      <label>Plates</label>
      <description>The plate count of clusters.csv and of the solid plates</description>
      <default>4</default>
      <constraints><minimum>1</minimum><maximum>1000</maximum><step>1</step></constraints>
    </integer>
    <integer>
      <name>maxPlates</name>
      <longflag>maxPlates</longflag>
      <label>Largest plate count tried</label>
      <description>fit.csv covers 1 to this many plates (at most the number of subjects)</description>
      <default>20</default>
      <constraints><minimum>1</minimum><maximum>1000</maximum><step>1</step></constraints>
    </integer>
    <integer>
      <name>restarts</name>
      <longflag>restarts</longflag>
      <label>Restarts</label>
      <description>k-means++ starts per plate count besides the warm start from the previous count</description>
      <default>10</default>
      <constraints><minimum>0</minimum><maximum>10000</maximum><step>1</step></constraints>
    </integer>
    <integer>
      <name>seed</name>
      <longflag>seed</longflag>
      <label>Seed</label>
      <description>The same seed gives the same clusters</description>
      <default>1</default>
      <constraints><minimum>0</minimum><maximum>2147483647</maximum><step>1</step></constraints>
    </integer>
    <double>
      <name>thickness</name>
      <longflag>thickness</longflag>
      <label>Thickness (mm)</label>
      <description>Thickness of the solid plates</description>
      <default>2</default>
      <constraints><minimum>0.001</minimum><maximum>100</maximum><step>0.1</step></constraints>
    </double>
    <double>
      <name>gap</name>
      <longflag>gap</longflag>
      <label>Gap (mm)</label>
      <description>Distance between the bone side of a solid plate and the template</description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>100</maximum><step>0.1</step></constraints>
    </double>
    <boolean>
      <name>noPictures</name>
      <longflag>noPictures</longflag>
      <label>No pictures</label>
      <description>Skip the PNG pictures (they need a display)</description>
      <default>false</default>
    </boolean>
  </parameters>
  <parameters>
    <label>Results</label>
    <description>What the run produced</description>
    <integer>
      <name>subjects</name>
      <label>Subjects</label>
      <description>Subjects of the model</description>
      <channel>output</channel>
      <default>0</default>
    </integer>
    <integer>
      <name>regionLandmarks</name>
      <label>Region landmarks</label>
      <description>Landmarks of the mean in the region of contact</description>
      <channel>output</channel>
      <default>0</default>
    </integer>
    <double>
      <name>e90</name>
      <label>E90 (mm)</label>
      <description>The 90 % fitting error of the chosen plate count, averaged over the subjects</description>
      <channel>output</channel>
      <default>0</default>
    </double>
  </parameters>
</executable>
