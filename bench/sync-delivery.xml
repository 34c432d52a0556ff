<?xml version="1.0" encoding="UTF-8"?>
<!-- Layered over deploy/cyclone/loopback.xml for ddsperf in control_path_vs_ddsperf.sh.
     loopback.xml delivers only writers with transport_priority >= 1 (the control profiles) on
     the receive thread and everything else through the delivery queue thread; ddsperf's
     writers have priority 0. With the threshold at 0 (Cyclone's default) ddsperf's samples take
     the same synchronous path as the control samples it is compared with. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <Internal>
      <SynchronousDeliveryPriorityThreshold>0</SynchronousDeliveryPriorityThreshold>
    </Internal>
  </Domain>
</CycloneDDS>
