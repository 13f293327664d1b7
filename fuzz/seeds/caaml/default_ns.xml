<?xml version="1.0" encoding="UTF-8"?>
<!-- tests/data/caaml/default_ns.xml: a CAAML v6 IACS snow profile in the default-namespace
     form (no prefix), lengths in m, densities in the stratigraphy layers (no densityProfile).
     Slope 10 deg; 180 kg/m^3 over 0-0.30 m, 220 over 0.30-0.50 m; two PSTs: 1 fails at
     0.50 m (mean density 196), r_c 0.30 of 1.20 m, Arr; 2 at 0.30 m (180), r_c 0.15 of 1.0 m, End. -->
<SnowProfile xmlns="http://caaml.org/Schemas/SnowProfileIACS/v6.0.6" xmlns:gml="http://www.opengis.net/gml" gml:id="test-default-ns">
  <timeRef><recordTime><TimeInstant><timePosition>2026-01-15T10:30:00Z</timePosition></TimeInstant></recordTime></timeRef>
  <srcRef><Person gml:id="obs"><name>test observer</name></Person></srcRef>
  <locRef gml:id="site">
    <name>test site</name>
    <obsPointSubType>snow profile</obsPointSubType>
    <validSlopeAngle><SlopeAnglePosition uom="deg"><position>10</position></SlopeAnglePosition></validSlopeAngle>
  </locRef>
  <snowProfileResultsOf>
    <SnowProfileMeasurements dir="top down">
      <stratProfile>
        <Layer>
          <depthTop uom="m">0</depthTop>
          <thickness uom="m">0.30</thickness>
          <grainFormPrimary>DF</grainFormPrimary>
          <density uom="kgm-3">180</density>
        </Layer>
        <Layer>
          <depthTop uom="m">0.30</depthTop>
          <thickness uom="m">0.20</thickness>
          <grainFormPrimary>RG</grainFormPrimary>
          <density uom="kgm-3">220</density>
        </Layer>
        <Layer>
          <depthTop uom="m">0.50</depthTop>
          <thickness uom="m">0.02</thickness>
          <grainFormPrimary>FC</grainFormPrimary>
        </Layer>
      </stratProfile>
      <stbTests>
        <PropSawTest>
          <failedOn>
            <Layer><depthTop uom="m">0.50</depthTop><thickness uom="m">0.02</thickness></Layer>
            <Results>
              <fracturePropagation>Arr</fracturePropagation>
              <cutLength uom="m">0.30</cutLength>
              <columnLength uom="m">1.20</columnLength>
            </Results>
          </failedOn>
        </PropSawTest>
        <PropSawTest>
          <failedOn>
            <Layer><depthTop uom="m">0.30</depthTop></Layer>
            <Results>
              <fracturePropagation>End</fracturePropagation>
              <cutLength uom="m">0.15</cutLength>
              <columnLength uom="m">1.0</columnLength>
            </Results>
          </failedOn>
        </PropSawTest>
      </stbTests>
    </SnowProfileMeasurements>
  </snowProfileResultsOf>
</SnowProfile>
