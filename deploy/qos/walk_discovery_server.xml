<?xml version="1.0" encoding="UTF-8"?>
<!-- A Fast DDS discovery server for the walking controller, for domains without multicast:
       fast-discovery-server -x deploy/qos/walk_discovery_server.xml
     and on every process  WALK_DISCOVERY_SERVER=<address>:<port>  (they become SUPER_CLIENTs,
     so tools like walk-recorder still see every topic). Edit three things per deployment: the
     address and port the server listens on (whitelisted too), and the domain id, which must be
     the domain of the clients. Server id 0 (GUID prefix 44.53.00.5f.45.50.52.4f.53.49.4d.41). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>walk_ds_udp</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>walk_ds_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="walk_discovery_server" is_default_profile="true">
      <domainId>0</domainId>
      <rtps>
        <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>
        <userTransports>
          <transport_id>walk_ds_udp</transport_id>
          <transport_id>walk_ds_shm</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address><port>11811</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
