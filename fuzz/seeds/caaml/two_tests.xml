<?xml version="1.0" encoding="UTF-8"?>
<!-- tests/data/caaml/two_tests.xml: a CAAML v6 IACS snow profile written for the tests from
     the schema's documentation (prefixed form, lengths in cm).  Slope 20 deg; densities
     150 kg/m^3 over 0-20 cm and 250 over 20-40 cm (mean 200 above 40 cm); three PSTs:
     1 fails at 40 cm, r_c 25 cm of 150, SF; 2 at 40 cm, r_c 20 of 200, End; 3 noFailure. -->
<caaml:SnowProfile xmlns:caaml="http://caaml.org/Schemas/SnowProfileIACS/v6.0.3"
                   xmlns:gml="http://www.opengis.net/gml" gml:id="test-two-tests">
  <caaml:timeRef>
    <caaml:recordTime><caaml:TimeInstant><caaml:timePosition>2026-02-01T11:00:00+01:00</caaml:timePosition></caaml:TimeInstant></caaml:recordTime>
  </caaml:timeRef>
  <caaml:srcRef><caaml:Person gml:id="observer"><caaml:name>test observer</caaml:name></caaml:Person></caaml:srcRef>
  <caaml:locRef gml:id="site">
    <caaml:name>test slope</caaml:name>
    <caaml:obsPointSubType>snow profile</caaml:obsPointSubType>
    <caaml:validElevation><caaml:ElevationPosition uom="m"><caaml:position>2400</caaml:position></caaml:ElevationPosition></caaml:validElevation>
    <caaml:validAspect><caaml:AspectPosition><caaml:position>N</caaml:position></caaml:AspectPosition></caaml:validAspect>
    <caaml:validSlopeAngle><caaml:SlopeAnglePosition uom="deg"><caaml:position>20</caaml:position></caaml:SlopeAnglePosition></caaml:validSlopeAngle>
  </caaml:locRef>
  <caaml:snowProfileResultsOf>
    <caaml:SnowProfileMeasurements dir="top down">
      <caaml:profileDepth uom="cm">120</caaml:profileDepth>
      <caaml:stratProfile>
        <caaml:Layer>
          <caaml:depthTop uom="cm">0</caaml:depthTop>
          <caaml:thickness uom="cm">20</caaml:thickness>
          <caaml:grainFormPrimary>RG</caaml:grainFormPrimary>
          <caaml:hardness uom="">4F</caaml:hardness>
        </caaml:Layer>
        <caaml:Layer>
          <caaml:depthTop uom="cm">20</caaml:depthTop>
          <caaml:thickness uom="cm">20</caaml:thickness>
          <caaml:grainFormPrimary>RG</caaml:grainFormPrimary>
          <caaml:hardness uom="">1F</caaml:hardness>
        </caaml:Layer>
        <caaml:Layer>
          <caaml:depthTop uom="cm">40</caaml:depthTop>
          <caaml:thickness uom="cm">3</caaml:thickness>
          <caaml:grainFormPrimary>SH</caaml:grainFormPrimary>
          <caaml:hardness uom="">F</caaml:hardness>
        </caaml:Layer>
      </caaml:stratProfile>
      <caaml:densityProfile>
        <caaml:densityMetaData><caaml:methodOfMeas>Snow Tube</caaml:methodOfMeas></caaml:densityMetaData>
        <caaml:Layer>
          <caaml:depthTop uom="cm">0</caaml:depthTop>
          <caaml:thickness uom="cm">20</caaml:thickness>
          <caaml:density uom="kgm-3">150</caaml:density>
        </caaml:Layer>
        <caaml:Layer>
          <caaml:depthTop uom="cm">20</caaml:depthTop>
          <caaml:thickness uom="cm">20</caaml:thickness>
          <caaml:density uom="kgm-3">250</caaml:density>
        </caaml:Layer>
      </caaml:densityProfile>
      <caaml:stbTests>
        <caaml:ExtColumnTest>
          <caaml:failedOn>
            <caaml:Layer><caaml:depthTop uom="cm">40</caaml:depthTop></caaml:Layer>
            <caaml:Results><caaml:testScore>ECTP12</caaml:testScore></caaml:Results>
          </caaml:failedOn>
        </caaml:ExtColumnTest>
        <caaml:PropSawTest>
          <caaml:failedOn>
            <caaml:Layer>
              <caaml:depthTop uom="cm">40</caaml:depthTop>
              <caaml:thickness uom="cm">3</caaml:thickness>
            </caaml:Layer>
            <caaml:Results>
              <caaml:fracturePropagation>SF</caaml:fracturePropagation>
              <caaml:cutLength uom="cm">25</caaml:cutLength>
              <caaml:columnLength uom="cm">150</caaml:columnLength>
            </caaml:Results>
          </caaml:failedOn>
        </caaml:PropSawTest>
        <caaml:PropSawTest>
          <caaml:failedOn>
            <caaml:Layer>
              <caaml:depthTop uom="cm">40</caaml:depthTop>
            </caaml:Layer>
            <caaml:Results>
              <caaml:fracturePropagation>End</caaml:fracturePropagation>
              <caaml:cutLength uom="cm">20</caaml:cutLength>
              <caaml:columnLength uom="cm">200</caaml:columnLength>
            </caaml:Results>
          </caaml:failedOn>
        </caaml:PropSawTest>
        <caaml:PropSawTest>
          <caaml:noFailure/>
        </caaml:PropSawTest>
      </caaml:stbTests>
    </caaml:SnowProfileMeasurements>
  </caaml:snowProfileResultsOf>
</caaml:SnowProfile>
