<?xml version="1.0" encoding="UTF-8"?>
<!-- QoS of the walking controller, by topic kind (DESIGN.md, "Topics").
     Loaded explicitly by walk_dds (env WALK_QOS_FILE overrides the path).
     Network: loopback only (UDPv4 on 127.0.0.1 plus shared memory, built-in transports off);
     WALK_DDS_INTERFACE and WALK_DISCOVERY_SERVER override it in code for multi-host runs. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <!-- Participants of one process talk through shared memory too: Fast DDS 2.9's intraprocess
       delivery crashed (StatefulWriter::intraprocess_gap) when an endpoint was deleted after
       another participant of the same process. -->
  <library_settings>
    <intraprocess_delivery>OFF</intraprocess_delivery>
  </library_settings>
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>walk_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>walk_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="walk_participant">
      <rtps>
        <userTransports>
          <transport_id>walk_udp_loopback</transport_id>
          <transport_id>walk_shm</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <!-- Every participant announces itself every 0.25 s (Fast DDS: 3 s). On loopback without
             multicast a participant that joins a running system may hear of the others only
             from their periodic announcements: walkctl saw the last of 7 services 0.07-2.6 s
             after its start (15 tries beside a soak), and a walkctl that lived 2-3 s came and
             went without the recorder matching its writer (3 of 17 pushes missing from a
             10-minute soak's recording). The lease (how long a silent participant stays known)
             is Fast DDS's default. -->
        <builtin>
          <discovery_config>
            <leaseDuration><sec>20</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>250000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- State streams (plant/state, estimator/com_state, wbc/joint_command, ...): every sample
         matters for lockstep and the recording. TRANSIENT_LOCAL because at start-up a reader
         can see its match before the writer does; the writer's history then still reaches it.
         Writer and reader keep 5000 samples (0.5 s of a lockstep run at 10x real time) so that a
         reader that fell behind (the recorder on a loaded machine) loses nothing. -->
    <data_writer profile_name="walk_state_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5000</depth></historyQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod>
      </times>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="walk_state_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- Plans and commands (planner/footstep_plan, walk/command, injector/perturbation):
         a late joiner gets the latest one. -->
    <data_writer profile_name="walk_plan_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
      </times>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="walk_plan_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- mpc/com_plan: a state stream with EXCLUSIVE ownership, so a hot-standby MPC (lower
         strength) takes over when the primary stops. A reader's deadline is how long a silent owner
         keeps the stream; in lockstep the plans come well under 1 ms apart, and the MPC repeats
         its last plan (every 20 ms) while the pipeline waits. The writer offers 50 ms, which the
         observers (recorder, walk-viz, the Foxglove bridge) take from discovery; the controllers'
         readers (this profile) ask for 100 ms. So in lockstep an observer has replaced the dead
         owner about 50 ms before the controller takes the standby's repeated plan and the walk
         moves on: with one deadline for all, a recorder whose timer fired a little after the
         controller's had no repeat left to take, and the recording lacked the hand-over's plan.
         (walk-launch's real time sets one deadline for both, WALK_OWNED_DEADLINE_MS: there the
         plant runs on and the hand-over drops plans for every reader anyway.)
         The writer keeps its history for late joiners (TRANSIENT_LOCAL, as the state streams):
         a reader's side may report the match before the writer's side has it, and a VOLATILE
         writer sends nothing to a reader it has not matched yet (the recorder lost the first
         plans of a run so). The controllers' readers stay VOLATILE: no old plan for them.
         LIVELINESS (AUTOMATIC, 5 s lease, asserted every 0.5 s): how a lockstep controller, which
         waits for each plan without a wall-clock limit, tells a dead MPC from a slow one; longer
         than a stall worth waiting for (the tests stop the MPC for 3 s), shorter than the plant's
         10 s lockstep command timeout. -->
    <data_writer profile_name="walk_owned_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5000</depth></historyQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod>
      </times>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>100</value></ownershipStrength>
        <deadline><period><sec>0</sec><nanosec>50000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>5</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>500000000</nanosec></announcement_period>
        </liveliness>
      </qos>
    </data_writer>
    <data_reader profile_name="walk_owned_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>5000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <deadline><period><sec>0</sec><nanosec>100000000</nanosec></period></deadline>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>5</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
      </qos>
    </data_reader>

    <!-- system/status: the latest status of every service, also for late joiners. -->
    <data_writer profile_name="walk_status_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="walk_status_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>20</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>
  </profiles>
</dds>
