<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS 2.9 QoS profiles of the mav system. Code asks for a profile by name:
  participants "wired" / "wireless", and one data_writer + data_reader profile per kind of stream
  (see runtime/src/topics.cpp for which stream uses which). docs/architecture.md explains them.
  video_fec, command and status are tuned for the vehicle - base station radio with `mav bench link`
  (each profile says which measurement decided what; docs/results.md, "The radio link", has the
  table for 0-30 % loss).
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- Datagrams below the ~1500 B MTU of a wireless link: no IP fragmentation, so one lost
           radio frame costs one DDS fragment, not a whole 64 kB datagram. -->
      <transport_descriptor>
        <transport_id>wireless_udp</transport_id>
        <type>UDPv4</type>
        <maxMessageSize>1400</maxMessageSize>
        <sendBufferSize>1048576</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>

    <!-- Wired / same host: Fast DDS builtin transports (shared memory + UDPv4). -->
    <participant profile_name="wired" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- Across the wireless link: UDPv4 with small datagrams only, and the asynchronous writers (the video's
         shards) paced to 9.4 Mbit/s of the radio's 10 (bytesPerPeriod 11750 every 10 ms), so the state, commands
         and acknowledgements never wait behind a whole frame's 64 kB burst in the radio's queue. Measured with
         `mav bench link` at 10 % loss: state p50 / p95 53 / 79 ms without it, 33 / 42 ms with it; video 98 %,
         p95 89 ms; at 8.5 Mbit/s the pacing was below the shards' own rate (video p50 296 ms, 92 %). -->
    <participant profile_name="wireless">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <throughputController><bytesPerPeriod>11750</bytesPerPeriod><periodMillisecs>10</periodMillisecs></throughputController>
        <userTransports><transport_id>wireless_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- video: Compressed front-camera frames across the link: a late frame is worthless, so never retransmit; keep only the newest; asynchronous so a slow link never blocks the camera thread. -->
    <data_writer profile_name="video">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="video">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- video_fec: The same frames as erasure-coded shards (runtime/sharded_pubsub.hpp), one datagram each: best
         effort (parity repairs losses without a round trip); asynchronous, so the wireless participant's
         throughput controller paces them to the radio and the camera thread never waits on the link; deep histories, because a frame's ~60 shards arrive as a burst
         and a depth-1 reader would overwrite most of them before its listener took them. Data sharing off: the
         shard type is bounded, and Fast DDS would otherwise hand shards between processes of one machine through
         shared memory, past the transport (and past the link emulation of a test). -->
    <data_writer profile_name="video_fec">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="video_fec">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>256</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- sensor: High-rate sensor streams (IMU 200 Hz, range, raw images on the vehicle, ground truth): the next sample supersedes a lost one; depth 10 absorbs bursts of IMU samples between reader wake-ups. -->
    <data_writer profile_name="sensor">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="sensor">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- sensor_history / imu_history: the vehicle-local sensor streams the state estimator integrates (down camera and
         altimeter / IMU), kept by the writer for 5 s (250 samples at 50 Hz / 1000 at 200 Hz), reliable and
         transient-local, so that a restarted state estimator gets what it missed and replays it from its last
         checkpoint (state_checkpoint.hpp) instead of starting a new frame. Heartbeats at once and every 100 ms,
         no response delays: the history reaches a new reader within a round trip, not a 3 s default heartbeat. Best-effort volatile readers (the direct VO
         across the link, the monitor, the recorder) match these writers unchanged and get no history. -->
    <data_writer profile_name="sensor_history">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>250</depth></historyQos>
        <resourceLimitsQos><max_samples>250</max_samples><max_instances>1</max_instances><max_samples_per_instance>250</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times><initialHeartbeatDelay><sec>0</sec><nanosec>1000000</nanosec></initialHeartbeatDelay><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod><nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="sensor_history">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>250</depth></historyQos>
        <resourceLimitsQos><max_samples>250</max_samples><max_instances>1</max_instances><max_samples_per_instance>250</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <data_writer profile_name="imu_history">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
        <resourceLimitsQos><max_samples>1000</max_samples><max_instances>1</max_instances><max_samples_per_instance>1000</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times><initialHeartbeatDelay><sec>0</sec><nanosec>1000000</nanosec></initialHeartbeatDelay><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod><nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="imu_history">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
        <resourceLimitsQos><max_samples>1000</max_samples><max_instances>1</max_instances><max_samples_per_instance>1000</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>
    <!-- state_history: the vehicle state (200 Hz) kept 5 s like imu_history, for the mapper: it places each depth map
         at the state of its keyframe's stamp, and a mapper restarted while the vehicle holds (its VO keyframe taken
         before the mapper came up) would otherwise find no state that old and drop every map. Volatile readers (the
         controller, the planner) are unchanged. -->
    <data_writer profile_name="state_history">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
        <resourceLimitsQos><max_samples>1000</max_samples><max_instances>1</max_instances><max_samples_per_instance>1000</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times><initialHeartbeatDelay><sec>0</sec><nanosec>1000000</nanosec></initialHeartbeatDelay><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod><nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="state_history">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
        <resourceLimitsQos><max_samples>1000</max_samples><max_instances>1</max_instances><max_samples_per_instance>1000</max_samples_per_instance></resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <times><heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- sensor_record: a reader of the sensor streams that must see every sample the transport delivers (recorders, the tests that count samples): still best effort, so it matches the sensor writers, with a deep history (400: the largest Fast DDS allows per instance by default, 2 s of IMU) so a reader thread descheduled on a loaded machine loses nothing it was sent. -->
    <data_reader profile_name="sensor_record">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>400</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- state: State-like streams (vehicle state, VO pose, wind, paths, clock): reliable so each reader converges to the newest value, keep-last-1 so a retransmission never delays a newer sample behind an older one. -->
    <data_writer profile_name="state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- latched: Rarely changing descriptions (camera_info): a late-joining reader gets the last value at once. -->
    <data_writer profile_name="latched">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="latched">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- command: commands to the vehicle (trajectory 15 Hz from the base station, attitude): reliable,
         last value kept for a controller that (re)joins late (transient local).
         - KEEP_LAST 5, not 1: a lost trajectory is repaired after a heartbeat and a round trip
           (~70-90 ms at 20 ms delay), longer than the 67 ms period, so with depth 1 the next command
           replaced it first: 81-94 % delivered at 10 % loss. Depth 3: 99.7 % (1 of 301 lost), p99
           115 ms; depth 5: 100 %, p99 116 ms (30 % loss: 99.3 % either way).
         - heartbeatPeriod 20 ms, nackResponseDelay 0, heartbeatResponseDelay 0: a trajectory is
           ~1.3 kB, one datagram, so repairing at once costs little and keeps p99 low.
         - deadline 200 ms on both ends: the planner refreshes the trajectory at ~15 Hz; a stream
           silent for 3 periods is a missed deadline Fast DDS counts (the controller's own timeout
           still decides when to brake). -->
    <data_writer profile_name="command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod><nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>5</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
      </qos>
      <times><heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- status: 1 Hz component heartbeats (the monitor calls a component STALE after 3 s of silence):
         reliable keep-last-1, heartbeatPeriod 100 ms, so the newest heartbeat always gets through:
         best effort (Fast DDS default reader) delivered 80 % at 10 % loss, reliable 100 %. -->
    <data_writer profile_name="status">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <times><heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod><nackResponseDelay><sec>0</sec><nanosec>5000000</nanosec></nackResponseDelay></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="status">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times><heartbeatResponseDelay><sec>0</sec><nanosec>5000000</nanosec></heartbeatResponseDelay></times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- bulk: Large base-station products (depth maps ~2.4 MB, octomaps): whole or not at all, newest only, asynchronous so the producer never waits on a slow reader. -->
    <data_writer profile_name="bulk">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>ASYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="bulk">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- event: Discrete events (collisions): none may be lost; the last 100 are kept for late joiners. -->
    <data_writer profile_name="event">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="event">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- truth: simulator ground truth at 200 Hz, from which the vehicle's simulated sensors are made: reliable so no IMU sample is missing, a deep history so a briefly slow reader catches up instead of skipping. -->
    <data_writer profile_name="truth">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="truth">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>100</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- tool: what `mav topic hz|echo` reads with. Best effort and volatile match any writer. -->
    <data_reader profile_name="tool">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- record: the recorder's readers (mav record, the recorder component), one per topic of any
         type: best effort and volatile so they match every writer; depth 64 (0.3 s of the
         200 Hz streams while the writer thread closes a chunk); payloads from a reusable pool
         (DYNAMIC_REUSABLE) sized by what is in flight: with PREALLOCATED_WITH_REALLOC every one
         of the history's slots grew to the largest sample of its topic (depth maps 2.4 MB) with
         calloc and page faults - half of the recorder's CPU in a 15 s flight - and would have held
         depth x 2.4 MB for ever. -->
    <data_reader profile_name="record">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>

    <!-- replay: mav replay's writers, one per recorded topic, whatever profile the topic was
         recorded from: RELIABLE and TRANSIENT_LOCAL offer the most (a writer matches readers
         asking for less: best-effort video readers, volatile state readers), and the offered
         200 ms deadline is what the command readers request (an offered deadline must be no
         longer than the requested one). Depth 10: a burst of IMU samples at the original timing
         is not overwritten before a reliable reader acknowledges it. -->
    <data_writer profile_name="replay">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>10</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <publishMode><kind>SYNCHRONOUS</kind></publishMode>
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <!-- garbage: mav fly --garbage's writers, bad samples onto every topic (issue 9). Offers the
         most, as replay does, so that every reader matches it (reliable, transient-local and
         deadline-requesting readers included); depth 1: what a late joiner gets is one bad
         sample, and a slow reader is never waited for. -->
    <data_writer profile_name="garbage">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <deadline><period><sec>0</sec><nanosec>200000000</nanosec></period></deadline>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
  </profiles>
</dds>
