<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS confined to this machine's loopback interface (docs/runtime.md, "Loopback").

    export CYCLONEDDS_URI=file://$PWD/config/cyclonedds-loopback.xml

  - Only 127.0.0.1 is used: nothing is sent to or heard from another machine.
  - No multicast: discovery is by unicast to the peer 127.0.0.1, which needs a participant
    index per process (ParticipantIndex auto). Each process of a domain takes the lowest free
    index; MaxAutoParticipantIndex bounds how many processes can share one domain on this
    machine: 64 covers a 20-robot `cotrack launch` (20 nodes, leader, plant, launch itself)
    and ROS 2 tools beside it, with room to spare. Unicast discovery sends to every index up
    to it, so a much larger number only costs discovery traffic.
  - Domain id="any": the domain id comes from the command line or ROS_DOMAIN_ID, as usual.
-->
<CycloneDDS>
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>64</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
