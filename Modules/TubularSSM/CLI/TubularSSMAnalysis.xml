<?xml version="1.0" encoding="UTF-8"?>
<executable>
  <category>Shape Analysis.TubularShape</category>
  <title>TubularSSMAnalysis</title>
  <description><![CDATA[Analyzes a TubularSSM shape model and writes a report folder a researcher reads: the model's quality for 1 to M modes (compactness per landmark, reconstruction, leave-one-out generalization and specificity as mean surface distances in mm, each with its standard error; quality.csv), the shape space (mean +- 3 SD of the first modes, the subjects' coefficients by group, the landmark covariance: covariance.vtp), and shape differences between groups landmark by landmark: Hotelling T2, unpaired or paired (pairs from the subject table), p-values by permutation of the group labels, Benjamini-Hochberg FDR (groups.vtp, groups-A-vs-B.vtp with HotellingT2, PValue, PValueCorrected, Significant and MeanDifference). index.html shows it all.]]></description>
  <version>0.1.0</version>
  <documentation-url>https://github.com/tubularshape/TubularShape#tubularssmanalysis</documentation-url>
  <license>BSD 3-Clause</license>
  <contributor>The TubularShape developers</contributor>
  <acknowledgements>Methods after the model-quality measures of MDL shape models and permutation Hotelling T2 tests of shape differences with FDR control.</acknowledgements>
  <parameters>
    <label>Input and output</label>
    <description>The model and where the report goes</description>
    <directory>
      <name>modelFolder</name>
      <label>Model folder</label>
      <description>The output folder of a TubularSSM run</description>
      <channel>input</channel>
      <index>0</index>
    </directory>
    <directory>
      <name>outputFolder</name>
      <label>Report folder</label>
      <description>A new or empty folder, or one this command wrote before (then replaced when the run succeeds)</description>
      <channel>output</channel>
      <index>1</index>
    </directory>
    <file fileExtensions=".csv,.tsv">
      <name>subjectTable</name>
      <longflag>subjectTable</longflag>
      <label>Subject table</label>
      <description>CSV or TSV with the columns id, group and pair; default: the groups and pairs stored in the model</description>
      <channel>input</channel>
    </file>
  </parameters>
  <parameters>
    <label>Group differences</label>
    <description>Which groups, which test</description>
    <string>
      <name>groupA</name>
      <longflag>groupA</longflag>
      <label>Group A</label>
      <description>The first group (empty: the two groups there are, or every pair of groups)</description>
      <default></default>
    </string>
    <string>
      <name>groupB</name>
      <longflag>groupB</longflag>
      <label>Group B</label>
      <description>The second group</description>
      <default></default>
    </string>
    <string>
      <name>covariate</name>
      <longflag>covariate</longflag>
      <label>Covariate</label>
      <description>A numeric column of the subject table (age, weight, ...): the shape is regressed on it landmark by landmark (slope in mm per unit, R squared), with p-values by permutation of the covariate and the false discovery rate at alpha; subjects without a value are left out and named</description>
      <default></default>
    </string>
    <string-enumeration>
      <name>test</name>
      <longflag>test</longflag>
      <label>Test</label>
      <description>auto: paired when every subject of the two groups has its pair in the other; unpaired; paired</description>
      <default>auto</default>
      <element>auto</element>
      <element>unpaired</element>
      <element>paired</element>
    </string-enumeration>
    <integer>
      <name>permutations</name>
      <longflag>permutations</longflag>
      <label>Permutations</label>
      <description>Random labellings per test (every labelling when there are fewer)</description>
      <default>10000</default>
      <constraints><minimum>1</minimum><maximum>10000000</maximum><step>1</step></constraints>
    </integer>
    <double>
      <name>alpha</name>
      <longflag>alpha</longflag>
      <label>FDR level</label>
      <description>False discovery rate of the significance maps</description>
      <default>0.05</default>
      <constraints><minimum>0.000001</minimum><maximum>0.5</maximum><step>0.01</step></constraints>
    </double>
    <integer>
      <name>seed</name>
      <longflag>seed</longflag>
      <label>Seed</label>
      <description>The same seed gives the same permutations and samples</description>
      <default>1</default>
      <constraints><minimum>0</minimum><maximum>2147483647</maximum><step>1</step></constraints>
    </integer>
  </parameters>
  <parameters>
    <label>Model quality and shape space</label>
    <description>How far the quality goes, what is drawn</description>
    <integer>
      <name>modes</name>
      <longflag>modes</longflag>
      <label>Modes</label>
      <description>Quality for 1 to this many modes (0: the modes holding 99 % of the variance)</description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>1000</maximum><step>1</step></constraints>
    </integer>
    <integer>
      <name>samples</name>
      <longflag>samples</longflag>
      <label>Specificity samples</label>
      <description>Random instances for the specificity</description>
      <default>200</default>
      <constraints><minimum>1</minimum><maximum>1000000</maximum><step>1</step></constraints>
    </integer>
    <integer>
      <name>shapeModes</name>
      <longflag>shapeModes</longflag>
      <label>Modes shown</label>
      <description>Mean +- 3 SD surfaces and pictures of the first modes</description>
      <default>3</default>
      <constraints><minimum>0</minimum><maximum>100</maximum><step>1</step></constraints>
    </integer>
    <boolean>
      <name>noQuality</name>
      <longflag>noQuality</longflag>
      <label>No quality</label>
      <description>Skip the model quality (quality.csv)</description>
      <default>false</default>
    </boolean>
    <boolean>
      <name>noPictures</name>
      <longflag>noPictures</longflag>
      <label>No pictures</label>
      <description>Skip the PNG pictures (they need a display)</description>
      <default>false</default>
    </boolean>
    <integer>
      <name>threads</name>
      <longflag>threads</longflag>
      <label>Threads</label>
      <description>Threads (0: all cores)</description>
      <default>0</default>
      <constraints><minimum>0</minimum><maximum>1024</maximum><step>1</step></constraints>
    </integer>
  </parameters>
  <parameters>
    <label>Results</label>
    <description>What the run produced</description>
    <integer>
      <name>comparisons</name>
      <label>Comparisons</label>
      <description>Group comparisons made</description>
      <channel>output</channel>
      <default>0</default>
    </integer>
    <integer>
      <name>discoveries</name>
      <label>Significant landmarks</label>
      <description>Landmarks significant in the first comparison</description>
      <channel>output</channel>
      <default>0</default>
    </integer>
  </parameters>
</executable>
