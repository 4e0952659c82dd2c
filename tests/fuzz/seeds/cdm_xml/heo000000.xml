<?xml version="1.0" encoding="UTF-8"?>
<cdm xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sanaregistry.org/r/ndmxml/ndmxml-1.0-master.xsd" id="CCSDS_CDM_VERS" version="1.0">
  <header>
    <COMMENT>Simulated by apsis casi (regime heo): not a real conjunction</COMMENT>
    <CREATION_DATE>2026-12-30T21:56:44.542</CREATION_DATE>
    <ORIGINATOR>APSIS CASI</ORIGINATOR>
    <MESSAGE_FOR>CASI heo000000 PRIMARY</MESSAGE_FOR>
    <MESSAGE_ID>CASI_heo000000</MESSAGE_ID>
  </header>
  <body>
    <relativeMetadataData>
      <COMMENT>HBR = 18.8203 [m]</COMMENT>
      <TCA>2027-01-01T21:56:44.542</TCA>
      <MISS_DISTANCE units="m">519.08034</MISS_DISTANCE>
      <RELATIVE_SPEED units="m/s">10108.811</RELATIVE_SPEED>
      <relativeStateVector>
        <RELATIVE_POSITION_R units="m">-219.31543</RELATIVE_POSITION_R>
        <RELATIVE_POSITION_T units="m">-302.94124</RELATIVE_POSITION_T>
        <RELATIVE_POSITION_N units="m">-359.96075</RELATIVE_POSITION_N>
        <RELATIVE_VELOCITY_R units="m/s">-1774.9863</RELATIVE_VELOCITY_R>
        <RELATIVE_VELOCITY_T units="m/s">-7054.9753</RELATIVE_VELOCITY_T>
        <RELATIVE_VELOCITY_N units="m/s">7018.8898</RELATIVE_VELOCITY_N>
      </relativeStateVector>
      <COLLISION_PROBABILITY>6.76360e-05</COLLISION_PROBABILITY>
      <COLLISION_PROBABILITY_METHOD>FOSTER-1992</COLLISION_PROBABILITY_METHOD>
    </relativeMetadataData>
    <segment>
      <metadata>
        <OBJECT>OBJECT1</OBJECT>
        <OBJECT_DESIGNATOR>Pheo000000</OBJECT_DESIGNATOR>
        <CATALOG_NAME>CASI</CATALOG_NAME>
        <OBJECT_NAME>CASI heo000000 PRIMARY</OBJECT_NAME>
        <INTERNATIONAL_DESIGNATOR>CASI-heo000000A</INTERNATIONAL_DESIGNATOR>
        <OBJECT_TYPE>PAYLOAD</OBJECT_TYPE>
        <EPHEMERIS_NAME>NONE</EPHEMERIS_NAME>
        <COVARIANCE_METHOD>CALCULATED</COVARIANCE_METHOD>
        <MANEUVERABLE>YES</MANEUVERABLE>
        <REF_FRAME>EME2000</REF_FRAME>
      </metadata>
      <data>
        <stateVector>
          <X units="km">4.044900720969935e+03</X>
          <Y units="km">5.879242086011056e+03</Y>
          <Z units="km">5.421108624191281e+02</Z>
          <X_DOT units="km/s">-6.767875394511895e+00</X_DOT>
          <Y_DOT units="km/s">6.594007609989977e+00</Y_DOT>
          <Z_DOT units="km/s">2.418212791512598e+00</Z_DOT>
        </stateVector>
        <covarianceMatrix>
          <CR_R units="m**2">3.289272291072036e+02</CR_R>
          <CT_R units="m**2">-6.815818666515822e+02</CT_R>
          <CT_T units="m**2">1.363908766670199e+05</CT_T>
          <CN_R units="m**2">0.0</CN_R>
          <CN_T units="m**2">0.0</CN_T>
          <CN_N units="m**2">5.500088429808125e+03</CN_N>
          <CRDOT_R units="m**2/s">0.0</CRDOT_R>
          <CRDOT_T units="m**2/s">-8.566318276878019e-01</CRDOT_T>
          <CRDOT_N units="m**2/s">0.0</CRDOT_N>
          <CRDOT_RDOT units="m**2/s**2">3.688329726884432e-03</CRDOT_RDOT>
          <CTDOT_R units="m**2/s">-1.002149536815988e-01</CTDOT_R>
          <CTDOT_T units="m**2/s">0.0</CTDOT_T>
          <CTDOT_N units="m**2/s">0.0</CTDOT_N>
          <CTDOT_RDOT units="m**2/s**2">0.0</CTDOT_RDOT>
          <CTDOT_TDOT units="m**2/s**2">3.557986008286087e-05</CTDOT_TDOT>
          <CNDOT_R units="m**2/s">0.0</CNDOT_R>
          <CNDOT_T units="m**2/s">0.0</CNDOT_T>
          <CNDOT_N units="m**2/s">0.0</CNDOT_N>
          <CNDOT_RDOT units="m**2/s**2">0.0</CNDOT_RDOT>
          <CNDOT_TDOT units="m**2/s**2">0.0</CNDOT_TDOT>
          <CNDOT_NDOT units="m**2/s**2">1.487353124482096e-04</CNDOT_NDOT>
        </covarianceMatrix>
      </data>
    </segment>
    <segment>
      <metadata>
        <OBJECT>OBJECT2</OBJECT>
        <OBJECT_DESIGNATOR>Sheo000000</OBJECT_DESIGNATOR>
        <CATALOG_NAME>CASI</CATALOG_NAME>
        <OBJECT_NAME>CASI heo000000 SECONDARY</OBJECT_NAME>
        <INTERNATIONAL_DESIGNATOR>CASI-heo000000B</INTERNATIONAL_DESIGNATOR>
        <OBJECT_TYPE>DEBRIS</OBJECT_TYPE>
        <EPHEMERIS_NAME>NONE</EPHEMERIS_NAME>
        <COVARIANCE_METHOD>CALCULATED</COVARIANCE_METHOD>
        <MANEUVERABLE>NO</MANEUVERABLE>
        <REF_FRAME>EME2000</REF_FRAME>
      </metadata>
      <data>
        <stateVector>
          <X units="km">4.044966419948754e+03</X>
          <Y units="km">5.878970232151308e+03</Y>
          <Z units="km">5.416735712996164e+02</Z>
          <X_DOT units="km/s">-9.663644528038859e-01</X_DOT>
          <Y_DOT units="km/s">-1.748511132113241e-02</Y_DOT>
          <Z_DOT units="km/s">7.400049975612507e+00</Z_DOT>
        </stateVector>
        <covarianceMatrix>
          <CR_R units="m**2">7.740612917813294e+02</CR_R>
          <CT_R units="m**2">-1.993427818194616e+03</CT_R>
          <CT_T units="m**2">6.719160286853218e+05</CT_T>
          <CN_R units="m**2">0.0</CN_R>
          <CN_T units="m**2">0.0</CN_T>
          <CN_N units="m**2">4.142934649437790e+03</CN_N>
          <CRDOT_R units="m**2/s">0.0</CRDOT_R>
          <CRDOT_T units="m**2/s">1.640756076393764e+02</CRDOT_T>
          <CRDOT_N units="m**2/s">0.0</CRDOT_N>
          <CRDOT_RDOT units="m**2/s**2">7.241316809698340e-01</CRDOT_RDOT>
          <CTDOT_R units="m**2/s">-1.196641170549284e+00</CTDOT_R>
          <CTDOT_T units="m**2/s">0.0</CTDOT_T>
          <CTDOT_N units="m**2/s">0.0</CTDOT_N>
          <CTDOT_RDOT units="m**2/s**2">0.0</CTDOT_RDOT>
          <CTDOT_TDOT units="m**2/s**2">3.336859253011238e-03</CTDOT_TDOT>
          <CNDOT_R units="m**2/s">0.0</CNDOT_R>
          <CNDOT_T units="m**2/s">0.0</CNDOT_T>
          <CNDOT_N units="m**2/s">0.0</CNDOT_N>
          <CNDOT_RDOT units="m**2/s**2">0.0</CNDOT_RDOT>
          <CNDOT_TDOT units="m**2/s**2">0.0</CNDOT_TDOT>
          <CNDOT_NDOT units="m**2/s**2">4.464888622638529e-03</CNDOT_NDOT>
        </covarianceMatrix>
      </data>
    </segment>
  </body>
</cdm>
