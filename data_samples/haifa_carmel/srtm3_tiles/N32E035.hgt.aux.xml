<PAMDataset>
  <Metadata>
    <MDI key="AREA_OR_POINT">Point</MDI>
  </Metadata>
  <PAMRasterBand band="1">
    <Metadata>
      <MDI key="STATISTICS_MAXIMUM">1243</MDI>
      <MDI key="STATISTICS_MEAN">301.91589688269</MDI>
      <MDI key="STATISTICS_MINIMUM">-370</MDI>
      <MDI key="STATISTICS_STDDEV">319.03930695359</MDI>
      <MDI key="STATISTICS_VALID_PERCENT">99.999</MDI>
    </Metadata>
  </PAMRasterBand>
</PAMDataset>
