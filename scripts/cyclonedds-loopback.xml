<?xml version="1.0" encoding="UTF-8"?>
<!--
  Cyclone DDS configuration that keeps all DDS traffic on loopback: the
  interface `lo` only, no multicast, unicast discovery of peers on 127.0.0.1.
  It matches the Rust participants of snn-nav, which are built with
  DomainParticipantBuilder::with_only_networks([127.0.0.1]).

  scripts/ros2_inspect.py uses it by default (it sets CYCLONEDDS_URI to this
  file unless given - -network). To use it with other Cyclone DDS programs
  (rmw_cyclonedds_cpp included):
    export CYCLONEDDS_URI=file://$PWD/scripts/cyclonedds-loopback.xml

  Several participants on one host: each takes the first free participant
  index (ParticipantIndex auto), i.e. the first free well-known unicast
  discovery port 7400 + 250 * domain + 10 + 2 * index, and announces itself
  to those ports of 127.0.0.1 for every index up to MaxAutoParticipantIndex.
  rustdds participants take indices the same way and announce themselves to
  indices 0..11 of 127.0.0.1. Keep fewer than 12 participants per domain
  (or raise both limits) for everyone to find everyone.

  For a real multi-host robot, do not use this file: pass - -network to
  ros2_inspect.py and point CYCLONEDDS_URI at a configuration naming your
  network interface (and AllowMulticast true, or a Peers list of the hosts).
-->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
