<?xml version="1.0" encoding="UTF-8" ?>
<!-- termes fleet, one host, shared memory only: the fastest transport
     between the world, the coordinator and the agents on one machine.
     Discovery also runs over shared memory. A process killed with -9 leaves
     segments in /dev/shm; termes launch cleans them (fastdds shm clean).
     Use: termes world INPUT --profile deploy/profiles/shm.xml -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>termes_shm</transport_id>
        <type>SHM</type>
        <!-- Room for a whole 4 MiB world state of a large workspace. -->
        <segment_size>16777216</segment_size>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="termes_participant">
      <rtps>
        <userTransports>
          <transport_id>termes_shm</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
