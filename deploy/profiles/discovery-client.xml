<?xml version="1.0" encoding="UTF-8" ?>
<!-- termes fleet across hosts without multicast: every node is a CLIENT of
     one Fast DDS discovery server, which only brokers discovery; data then
     flows peer to peer over UDPv4 unicast. Start the server on a host all
     nodes can reach (see deploy/docs/multi-host.md):
         fastdds discovery --server-id 0 --ip-address 10.0.0.1 --port 11811
     and set the address below to that host's. Server id 0 has the GUID
     prefix 44.53.00.5f.45.50.52.4f.53.49.4d.41. The DDS domain id does not
     separate fleets under a discovery server: run one server per fleet.
     Use: termes agent --id 0 --profile deploy/profiles/discovery-client.xml -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>termes_udp</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="termes_participant">
      <rtps>
        <userTransports>
          <transport_id>termes_udp</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
              <RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41">
                <metatrafficUnicastLocatorList>
                  <locator>
                    <udpv4>
                      <address>127.0.0.1</address>
                      <port>11811</port>
                    </udpv4>
                  </locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>
            </discoveryServersList>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
