<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS configuration for a mesh on one machine: loopback only, nothing leaves it.
     Used by the README's main job and by every test (each test on a domain of its own). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces><NetworkInterface name="lo"/></Interfaces>
      <!-- lo has no MULTICAST flag; Cyclone then discovers peers by unicast over participant
           indices. -->
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <!-- Unicast discovery on lo admits only ~9 processes per domain with the default
           index range; a mesh plus tools needs more. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>60</MaxAutoParticipantIndex>
      <Peers><Peer Address="127.0.0.1"/></Peers>
      <!-- A crashed process's endpoints are dropped after 2 s instead of 10 s. -->
      <LeaseDuration>2 s</LeaseDuration>
    </Discovery>
    <Internal>
      <!-- Control writers use transport_priority 1 (qos/profiles.yaml): their samples are
           delivered on the receive thread, everything else through the delivery queue. -->
      <SynchronousDeliveryPriorityThreshold>1</SynchronousDeliveryPriorityThreshold>
      <!-- Room for a few 600 KB depth frames in flight (the OS default is ~208 KB). -->
      <SocketReceiveBufferSize min="default" max="4MB"/>
      <!-- A deleted reliable writer waits this long for acknowledgements of what it wrote
           last (default 1 s); a stopping service must be gone within 1 s. -->
      <WriterLingerDuration>200 ms</WriterLingerDuration>
    </Internal>
  </Domain>
</CycloneDDS>
