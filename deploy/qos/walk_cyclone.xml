<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS (0.10) configuration for tools that join the walking controller's domain.
     Loopback only, like deploy/qos/walk_qos.xml on the Fast DDS side: the one interface is
     127.0.0.1, multicast is off, and participants are found by unicast SPDP to 127.0.0.1 on the
     ports of participant indices 0..MaxAutoParticipantIndex (the Fast DDS services take indices
     0, 1, 2, ... in start order; a full system uses about 10).
     Use it with CYCLONEDDS_URI=file:///path/to/walk_cyclone.xml, or pass its text to
     dds_create_domain(). The domain id is not set here: it comes from the application. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <DontRoute>true</DontRoute>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Announce every second (default 30 s): a participant that missed the first
           announcement, or started later, is found within a second. -->
      <SPDPInterval>1s</SPDPInterval>
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
