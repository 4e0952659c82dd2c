<?xml version="1.0" encoding="UTF-8"?>
<cdm xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sanaregistry.org/r/ndmxml/ndmxml-1.0-master.xsd" id="CCSDS_CDM_VERS" version="1.0">
  <header>
    <COMMENT>Simulated by apsis casi (regime geo): not a real conjunction</COMMENT>
    <CREATION_DATE>2027-02-17T09:30:50.416</CREATION_DATE>
    <ORIGINATOR>APSIS CASI</ORIGINATOR>
    <MESSAGE_FOR>CASI geo000000 PRIMARY</MESSAGE_FOR>
    <MESSAGE_ID>CASI_geo000000</MESSAGE_ID>
  </header>
  <body>
    <relativeMetadataData>
      <COMMENT>HBR = 25.0083 [m]</COMMENT>
      <TCA>2027-02-19T09:30:50.416</TCA>
      <MISS_DISTANCE units="m">106.50566</MISS_DISTANCE>
      <RELATIVE_SPEED units="m/s">7.2050478</RELATIVE_SPEED>
      <relativeStateVector>
        <RELATIVE_POSITION_R units="m">98.33813</RELATIVE_POSITION_R>
        <RELATIVE_POSITION_T units="m">40.865563</RELATIVE_POSITION_T>
        <RELATIVE_POSITION_N units="m">-1.753151</RELATIVE_POSITION_N>
        <RELATIVE_VELOCITY_R units="m/s">0.12575339</RELATIVE_VELOCITY_R>
        <RELATIVE_VELOCITY_T units="m/s">0.0064419649</RELATIVE_VELOCITY_T>
        <RELATIVE_VELOCITY_N units="m/s">7.2039474</RELATIVE_VELOCITY_N>
      </relativeStateVector>
      <COLLISION_PROBABILITY>9.13637e-05</COLLISION_PROBABILITY>
      <COLLISION_PROBABILITY_METHOD>FOSTER-1992</COLLISION_PROBABILITY_METHOD>
    </relativeMetadataData>
    <segment>
      <metadata>
        <OBJECT>OBJECT1</OBJECT>
        <OBJECT_DESIGNATOR>Pgeo000000</OBJECT_DESIGNATOR>
        <CATALOG_NAME>CASI</CATALOG_NAME>
        <OBJECT_NAME>CASI geo000000 PRIMARY</OBJECT_NAME>
        <INTERNATIONAL_DESIGNATOR>CASI-geo000000A</INTERNATIONAL_DESIGNATOR>
        <OBJECT_TYPE>PAYLOAD</OBJECT_TYPE>
        <EPHEMERIS_NAME>NONE</EPHEMERIS_NAME>
        <COVARIANCE_METHOD>CALCULATED</COVARIANCE_METHOD>
        <MANEUVERABLE>YES</MANEUVERABLE>
        <REF_FRAME>EME2000</REF_FRAME>
      </metadata>
      <data>
        <stateVector>
          <X units="km">4.026653848251350e+04</X>
          <Y units="km">1.250075522919764e+04</Y>
          <Z units="km">2.138582495029146e+02</Z>
          <X_DOT units="km/s">-9.117281576463870e-01</X_DOT>
          <Y_DOT units="km/s">2.936405772193661e+00</Y_DOT>
          <Z_DOT units="km/s">-2.127538746445969e-03</Z_DOT>
        </stateVector>
        <covarianceMatrix>
          <CR_R units="m**2">3.588933578940440e+03</CR_R>
          <CT_R units="m**2">-1.106365717668851e+03</CT_R>
          <CT_T units="m**2">9.206737908291590e+03</CT_T>
          <CN_R units="m**2">0.0</CN_R>
          <CN_T units="m**2">0.0</CN_T>
          <CN_N units="m**2">7.533272941283165e+02</CN_N>
          <CRDOT_R units="m**2/s">0.0</CRDOT_R>
          <CRDOT_T units="m**2/s">1.716183247129459e-01</CRDOT_T>
          <CRDOT_N units="m**2/s">0.0</CRDOT_N>
          <CRDOT_RDOT units="m**2/s**2">4.896268827539865e-05</CRDOT_RDOT>
          <CTDOT_R units="m**2/s">-4.406550887850539e-01</CTDOT_R>
          <CTDOT_T units="m**2/s">0.0</CTDOT_T>
          <CTDOT_N units="m**2/s">0.0</CTDOT_N>
          <CTDOT_RDOT units="m**2/s**2">0.0</CTDOT_RDOT>
          <CTDOT_TDOT units="m**2/s**2">7.634575365005870e-05</CTDOT_TDOT>
          <CNDOT_R units="m**2/s">0.0</CNDOT_R>
          <CNDOT_T units="m**2/s">0.0</CNDOT_T>
          <CNDOT_N units="m**2/s">0.0</CNDOT_N>
          <CNDOT_RDOT units="m**2/s**2">0.0</CNDOT_RDOT>
          <CNDOT_TDOT units="m**2/s**2">0.0</CNDOT_TDOT>
          <CNDOT_NDOT units="m**2/s**2">4.006297326932239e-06</CNDOT_NDOT>
        </covarianceMatrix>
      </data>
    </segment>
    <segment>
      <metadata>
        <OBJECT>OBJECT2</OBJECT>
        <OBJECT_DESIGNATOR>Sgeo000000</OBJECT_DESIGNATOR>
        <CATALOG_NAME>CASI</CATALOG_NAME>
        <OBJECT_NAME>CASI geo000000 SECONDARY</OBJECT_NAME>
        <INTERNATIONAL_DESIGNATOR>CASI-geo000000B</INTERNATIONAL_DESIGNATOR>
        <OBJECT_TYPE>DEBRIS</OBJECT_TYPE>
        <EPHEMERIS_NAME>NONE</EPHEMERIS_NAME>
        <COVARIANCE_METHOD>CALCULATED</COVARIANCE_METHOD>
        <MANEUVERABLE>NO</MANEUVERABLE>
        <REF_FRAME>EME2000</REF_FRAME>
      </metadata>
      <data>
        <stateVector>
          <X units="km">4.026662029044401e+04</X>
          <Y units="km">1.250082341477461e+04</Y>
          <Z units="km">2.138569668963008e+02</Z>
          <X_DOT units="km/s">-9.116463445162214e-01</X_DOT>
          <Y_DOT units="km/s">2.936443134333593e+00</Y_DOT>
          <Z_DOT units="km/s">5.076947676920912e-03</Z_DOT>
        </stateVector>
        <covarianceMatrix>
          <CR_R units="m**2">1.313550493052944e+05</CR_R>
          <CT_R units="m**2">-7.241685656382804e+05</CT_R>
          <CT_T units="m**2">8.428840860874525e+07</CT_T>
          <CN_R units="m**2">0.0</CN_R>
          <CN_T units="m**2">0.0</CN_T>
          <CN_N units="m**2">7.955765192214721e+04</CN_N>
          <CRDOT_R units="m**2/s">0.0</CRDOT_R>
          <CRDOT_T units="m**2/s">1.033058584866034e+03</CRDOT_T>
          <CRDOT_N units="m**2/s">0.0</CRDOT_N>
          <CRDOT_RDOT units="m**2/s**2">4.482572564841513e-01</CRDOT_RDOT>
          <CTDOT_R units="m**2/s">-1.486510646380888e+01</CTDOT_R>
          <CTDOT_T units="m**2/s">0.0</CTDOT_T>
          <CTDOT_N units="m**2/s">0.0</CTDOT_N>
          <CTDOT_RDOT units="m**2/s**2">0.0</CTDOT_RDOT>
          <CTDOT_TDOT units="m**2/s**2">2.794256292119511e-03</CTDOT_TDOT>
          <CNDOT_R units="m**2/s">0.0</CNDOT_R>
          <CNDOT_T units="m**2/s">0.0</CNDOT_T>
          <CNDOT_N units="m**2/s">0.0</CNDOT_N>
          <CNDOT_RDOT units="m**2/s**2">0.0</CNDOT_RDOT>
          <CNDOT_TDOT units="m**2/s**2">0.0</CNDOT_TDOT>
          <CNDOT_NDOT units="m**2/s**2">4.230984470057094e-04</CNDOT_NDOT>
        </covarianceMatrix>
      </data>
    </segment>
  </body>
</cdm>
