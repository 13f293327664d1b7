<?xml version="1.0" encoding="UTF-8"?>
<!-- params/examples/field_profile.xml: the worked example of README.md, "From your field book to a
     prediction".  A made-up CAAML v6 IACS snow profile (not field data), as a field book would fill
     it: a 15 deg slope, a two-layer slab over buried surface hoar at 45 cm, two PSTs in it. -->
<caaml:SnowProfile xmlns:caaml="http://caaml.org/Schemas/SnowProfileIACS/v6.0.3"
                   xmlns:gml="http://www.opengis.net/gml" gml:id="example-profile">
  <caaml:timeRef>
    <caaml:recordTime><caaml:TimeInstant><caaml:timePosition>2026-02-10T10:15:00+01:00</caaml:timePosition></caaml:TimeInstant></caaml:recordTime>
  </caaml:timeRef>
  <caaml:srcRef><caaml:Person gml:id="observer"><caaml:name>example observer</caaml:name></caaml:Person></caaml:srcRef>
  <caaml:locRef gml:id="site">
    <caaml:name>example slope</caaml:name>
    <caaml:obsPointSubType>snow profile</caaml:obsPointSubType>
    <caaml:validElevation><caaml:ElevationPosition uom="m"><caaml:position>2250</caaml:position></caaml:ElevationPosition></caaml:validElevation>
    <caaml:validAspect><caaml:AspectPosition><caaml:position>NE</caaml:position></caaml:AspectPosition></caaml:validAspect>
    <caaml:validSlopeAngle><caaml:SlopeAnglePosition uom="deg"><caaml:position>15</caaml:position></caaml:SlopeAnglePosition></caaml:validSlopeAngle>
  </caaml:locRef>
  <caaml:snowProfileResultsOf>
    <caaml:SnowProfileMeasurements dir="top down">
      <caaml:stratProfile>
        <caaml:Layer>
          <caaml:depthTop uom="cm">0</caaml:depthTop>
          <caaml:thickness uom="cm">25</caaml:thickness>
          <caaml:grainFormPrimary>RG</caaml:grainFormPrimary>
          <caaml:hardness uom="">4F</caaml:hardness>
        </caaml:Layer>
        <caaml:Layer>
          <caaml:depthTop uom="cm">25</caaml:depthTop>
          <caaml:thickness uom="cm">20</caaml:thickness>
          <caaml:grainFormPrimary>RG</caaml:grainFormPrimary>
          <caaml:hardness uom="">1F</caaml:hardness>
        </caaml:Layer>
        <caaml:Layer>
          <caaml:depthTop uom="cm">45</caaml:depthTop>
          <caaml:thickness uom="cm">2</caaml:thickness>
          <caaml:grainFormPrimary>SH</caaml:grainFormPrimary>
          <caaml:hardness uom="">F</caaml:hardness>
        </caaml:Layer>
      </caaml:stratProfile>
      <caaml:densityProfile>
        <caaml:densityMetaData><caaml:methodOfMeas>Snow Cylinder</caaml:methodOfMeas></caaml:densityMetaData>
        <caaml:Layer>
          <caaml:depthTop uom="cm">0</caaml:depthTop>
          <caaml:thickness uom="cm">25</caaml:thickness>
          <caaml:density uom="kgm-3">160</caaml:density>
        </caaml:Layer>
        <caaml:Layer>
          <caaml:depthTop uom="cm">25</caaml:depthTop>
          <caaml:thickness uom="cm">20</caaml:thickness>
          <caaml:density uom="kgm-3">230</caaml:density>
        </caaml:Layer>
      </caaml:densityProfile>
      <caaml:stbTests>
        <caaml:PropSawTest>
          <caaml:failedOn>
            <caaml:Layer>
              <caaml:depthTop uom="cm">45</caaml:depthTop>
              <caaml:thickness uom="cm">2</caaml:thickness>
            </caaml:Layer>
            <caaml:Results>
              <caaml:fracturePropagation>SF</caaml:fracturePropagation>
              <caaml:cutLength uom="cm">20</caaml:cutLength>
              <caaml:columnLength uom="cm">150</caaml:columnLength>
            </caaml:Results>
          </caaml:failedOn>
        </caaml:PropSawTest>
        <caaml:PropSawTest>
          <caaml:failedOn>
            <caaml:Layer>
              <caaml:depthTop uom="cm">45</caaml:depthTop>
              <caaml:thickness uom="cm">2</caaml:thickness>
            </caaml:Layer>
            <caaml:Results>
              <caaml:fracturePropagation>End</caaml:fracturePropagation>
              <caaml:cutLength uom="cm">22</caaml:cutLength>
              <caaml:columnLength uom="cm">100</caaml:columnLength>
            </caaml:Results>
          </caaml:failedOn>
        </caaml:PropSawTest>
      </caaml:stbTests>
    </caaml:SnowProfileMeasurements>
  </caaml:snowProfileResultsOf>
</caaml:SnowProfile>
