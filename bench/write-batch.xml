<?xml version="1.0" encoding="UTF-8"?>
<!-- Layered over deploy/cyclone/loopback.xml for the throughput runs of
     transport_vs_ddsperf.sh: ddsperf always turns write batching on (dds_write_set_batch), so
     the mesh publisher runs with the same setting to be compared like with like. The shipped
     configs leave it off: it delays small samples until a message fills up. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <Internal>
      <WriteBatch>true</WriteBatch>
    </Internal>
  </Domain>
</CycloneDDS>
