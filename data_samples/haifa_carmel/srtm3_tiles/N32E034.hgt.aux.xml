<PAMDataset>
  <Metadata>
    <MDI key="AREA_OR_POINT">Point</MDI>
  </Metadata>
  <PAMRasterBand band="1">
    <Metadata>
      <MDI key="STATISTICS_MAXIMUM">368</MDI>
      <MDI key="STATISTICS_MEAN">5.7861815126308</MDI>
      <MDI key="STATISTICS_MINIMUM">-9</MDI>
      <MDI key="STATISTICS_STDDEV">22.513770096773</MDI>
      <MDI key="STATISTICS_VALID_PERCENT">100</MDI>
    </Metadata>
  </PAMRasterBand>
</PAMDataset>
