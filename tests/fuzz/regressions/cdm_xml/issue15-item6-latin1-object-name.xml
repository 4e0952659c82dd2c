<?xml version="1.0" encoding="UTF-8"?>
<cdm xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sanaregistry.org/r/ndmxml/ndmxml-1.0-master.xsd" id="CCSDS_CDM_VERS" version="1.0">
  <header>
    <COMMENT>Simulated by apsis casi (regime leo): not a real conjunction</COMMENT>
    <CREATION_DATE>2027-05-20T20:32:33.924</CREATION_DATE>
    <ORIGINATOR>APSIS CASI</ORIGINATOR>
    <MESSAGE_FOR>CASI leo000000 PRIMARY</MESSAGE_FOR>
    <MESSAGE_ID>CASI_leo000000</MESSAGE_ID>
  </header>
  <body>
    <relativeMetadataData>
      <COMMENT>HBR = 20.9733 [m]</COMMENT>
      <TCA>2027-05-22T20:32:33.924</TCA>
      <MISS_DISTANCE units="m">43.326271</MISS_DISTANCE>
      <RELATIVE_SPEED units="m/s">10394.377</RELATIVE_SPEED>
      <relativeStateVector>
        <RELATIVE_POSITION_R units="m">-35.596531</RELATIVE_POSITION_R>
        <RELATIVE_POSITION_T units="m">18.191503</RELATIVE_POSITION_T>
        <RELATIVE_POSITION_N units="m">16.706942</RELATIVE_POSITION_N>
        <RELATIVE_VELOCITY_R units="m/s">27.94545</RELATIVE_VELOCITY_R>
        <RELATIVE_VELOCITY_T units="m/s">-7001.1719</RELATIVE_VELOCITY_T>
        <RELATIVE_VELOCITY_N units="m/s">7682.8307</RELATIVE_VELOCITY_N>
      </relativeStateVector>
      <COLLISION_PROBABILITY>0.014642</COLLISION_PROBABILITY>
      <COLLISION_PROBABILITY_METHOD>FOSTER-1992</COLLISION_PROBABILITY_METHOD>
    </relativeMetadataData>
    <segment>
      <metadata>
        <OBJECT>OBJECT1</OBJECT>
        <OBJECT_DESIGNATOR>Pleo000000</OBJECT_DESIGNATOR>
        <CATALOG_NAME>CASI</CATALOG_NAME>
        <OBJECT_NAME>SAT été</OBJECT_NAME>
        <INTERNATIONAL_DESIGNATOR>CASI-leo000000A</INTERNATIONAL_DESIGNATOR>
        <OBJECT_TYPE>PAYLOAD</OBJECT_TYPE>
        <EPHEMERIS_NAME>NONE</EPHEMERIS_NAME>
        <COVARIANCE_METHOD>CALCULATED</COVARIANCE_METHOD>
        <MANEUVERABLE>YES</MANEUVERABLE>
        <REF_FRAME>EME2000</REF_FRAME>
      </metadata>
      <data>
        <stateVector>
          <X units="km">-2.902986464379774e+03</X>
          <Y units="km">-5.889512764585967e+03</Y>
          <Z units="km">-1.297527547186940e+03</Z>
          <X_DOT units="km/s">6.723041419345900e+00</X_DOT>
          <Y_DOT units="km/s">-3.573691828923002e+00</Y_DOT>
          <Z_DOT units="km/s">1.323630032667928e+00</Z_DOT>
        </stateVector>
        <covarianceMatrix>
          <CR_R units="m**2">7.552683454294191e+02</CR_R>
          <CT_R units="m**2">-4.324755038773957e+01</CT_R>
          <CT_T units="m**2">1.240191529408749e+03</CT_T>
          <CN_R units="m**2">0.0</CN_R>
          <CN_T units="m**2">0.0</CN_T>
          <CN_N units="m**2">1.426162943244073e+01</CN_N>
          <CRDOT_R units="m**2/s">0.0</CRDOT_R>
          <CRDOT_T units="m**2/s">-3.145021378173647e-01</CRDOT_T>
          <CRDOT_N units="m**2/s">0.0</CRDOT_N>
          <CRDOT_RDOT units="m**2/s**2">1.634781386260990e-03</CRDOT_RDOT>
          <CTDOT_R units="m**2/s">-1.287404118658785e+00</CTDOT_R>
          <CTDOT_T units="m**2/s">0.0</CTDOT_T>
          <CTDOT_N units="m**2/s">0.0</CTDOT_N>
          <CTDOT_RDOT units="m**2/s**2">0.0</CTDOT_RDOT>
          <CTDOT_TDOT units="m**2/s**2">3.982283714931619e-03</CTDOT_TDOT>
          <CNDOT_R units="m**2/s">0.0</CNDOT_R>
          <CNDOT_T units="m**2/s">0.0</CNDOT_T>
          <CNDOT_N units="m**2/s">0.0</CNDOT_N>
          <CNDOT_RDOT units="m**2/s**2">0.0</CNDOT_RDOT>
          <CNDOT_TDOT units="m**2/s**2">0.0</CNDOT_TDOT>
          <CNDOT_NDOT units="m**2/s**2">1.879923042614317e-05</CNDOT_NDOT>
        </covarianceMatrix>
      </data>
    </segment>
    <segment>
      <metadata>
        <OBJECT>OBJECT2</OBJECT>
        <OBJECT_DESIGNATOR>Sleo000000</OBJECT_DESIGNATOR>
        <CATALOG_NAME>CASI</CATALOG_NAME>
        <OBJECT_NAME>CASI leo000000 SECONDARY</OBJECT_NAME>
        <INTERNATIONAL_DESIGNATOR>CASI-leo000000B</INTERNATIONAL_DESIGNATOR>
        <OBJECT_TYPE>DEBRIS</OBJECT_TYPE>
        <EPHEMERIS_NAME>NONE</EPHEMERIS_NAME>
        <COVARIANCE_METHOD>CALCULATED</COVARIANCE_METHOD>
        <MANEUVERABLE>NO</MANEUVERABLE>
        <REF_FRAME>EME2000</REF_FRAME>
      </metadata>
      <data>
        <stateVector>
          <X units="km">-2.902959243469168e+03</X>
          <Y units="km">-5.889491488532887e+03</Y>
          <Z units="km">-1.297501403022975e+03</Z>
          <X_DOT units="km/s">-1.215502939184959e+00</X_DOT>
          <Y_DOT units="km/s">-1.063395061599949e+00</Y_DOT>
          <Z_DOT units="km/s">7.546250089399953e+00</Z_DOT>
        </stateVector>
        <covarianceMatrix>
          <CR_R units="m**2">1.404765871996587e+03</CR_R>
          <CT_R units="m**2">-4.399769293186810e+03</CT_R>
          <CT_T units="m**2">1.067378337914054e+05</CT_T>
          <CN_R units="m**2">0.0</CN_R>
          <CN_T units="m**2">0.0</CN_T>
          <CN_N units="m**2">3.838003226148655e+03</CN_N>
          <CRDOT_R units="m**2/s">0.0</CRDOT_R>
          <CRDOT_T units="m**2/s">-1.234558691950814e+01</CRDOT_T>
          <CRDOT_N units="m**2/s">0.0</CRDOT_N>
          <CRDOT_RDOT units="m**2/s**2">1.406984483882074e-01</CRDOT_RDOT>
          <CTDOT_R units="m**2/s">-2.854170558291941e+00</CTDOT_R>
          <CTDOT_T units="m**2/s">0.0</CTDOT_T>
          <CTDOT_N units="m**2/s">0.0</CTDOT_N>
          <CTDOT_RDOT units="m**2/s**2">0.0</CTDOT_RDOT>
          <CTDOT_TDOT units="m**2/s**2">7.406872390717062e-03</CTDOT_TDOT>
          <CNDOT_R units="m**2/s">0.0</CNDOT_R>
          <CNDOT_T units="m**2/s">0.0</CNDOT_T>
          <CNDOT_N units="m**2/s">0.0</CNDOT_N>
          <CNDOT_RDOT units="m**2/s**2">0.0</CNDOT_RDOT>
          <CNDOT_TDOT units="m**2/s**2">0.0</CNDOT_TDOT>
          <CNDOT_NDOT units="m**2/s**2">5.059134888228649e-03</CNDOT_NDOT>
        </covarianceMatrix>
      </data>
    </segment>
  </body>
</cdm>
