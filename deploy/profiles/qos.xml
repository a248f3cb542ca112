<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Topic QoS for every Curbside writer and reader, referenced by profile name from code (QoS lives
  only here). Transport/participant profiles (loopback.xml, ...) are separate files, so the same
  QoS serves every deployment. docs/idl.md explains each choice.
  Fast DDS defaults that bite (shared/dds/NOTES.md): writers default to TRANSIENT_LOCAL and
  max_instances = 10; max_samples must be >= max_instances * max_samples_per_instance.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <!-- curbside-dds-probe and the DDS round-trip test: nothing may be lost, order per key kept.
         Seen here (Fast DDS 2.9.1, under ThreadSanitizer's slowdown): with RELIABLE KEEP_ALL,
         frames were lost whenever a writer or reader reached its per-instance resource limit
         (200), VOLATILE or TRANSIENT_LOCAL alike. So the histories are sized above any burst the
         probe sends (10,000 per vehicle) and grow on demand (DYNAMIC_REUSABLE), and the writer
         is TRANSIENT_LOCAL, which the library documents as blocking rather than discarding.
         The reader is TRANSIENT_LOCAL too: a VOLATILE reader that matches the writer after the
         writer has matched it (discovery is asymmetric) or re-matches it after a lease hiccup
         starts at the writer's newest sample, and the samples before it are gone (seen in CI
         under TSan: frames 0..16 of one vehicle, and one frame mid-burst). -->
    <data_writer profile_name="curbside_probe_reliable_writer">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>1280000</max_samples>
          <max_instances>128</max_instances>
          <max_samples_per_instance>10000</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability>
          <kind>RELIABLE</kind>
          <max_blocking_time><sec>10</sec></max_blocking_time>
        </reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="curbside_probe_reliable_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>1280000</max_samples>
          <max_instances>128</max_instances>
          <max_samples_per_instance>10000</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
    <!-- ===================== curbsided (service/README.md, docs/idl.md) =====================
         Sizing: up to 2048 vehicles (keyed instances; the library default max_instances = 10
         would refuse the 11th) and max_samples = max_instances x depth exactly (Fast DDS refuses
         an entity with less). Histories grow on demand from a small allocated_samples, so an
         idle service is small while the bound stays finite. The service's features reader and
         intent writer use DYNAMIC_REUSABLE: payloads are sized to the samples actually seen and
         reused; PREALLOCATED_WITH_REALLOC sizes every payload for the IDL maximum (75 KB for a
         FeatureFrame), which made the resident set grow by ~30 MB under overload here. -->

    <!-- features, client side: RELIABLE so a healthy link loses nothing; VOLATILE because a
         stale frame replayed to a late-joining service is worthless; KEEP_LAST 4 per vehicle
         so a slow service makes the client drop its OWN oldest frames instead of blocking.
         A heartbeat every 100 ms: a reliable reader delivers a writer's samples in order, so one
         sample lost in transport holds back all that follow it until the repair, which comes
         after the writer's next heartbeat; with Fast DDS's default of 3 s, the writer's vehicles
         went unanswered for up to 3 s and then only their newest 4 frames were left (docs/idl.md,
         "Limits"). The same for every writer below that carries a live stream. -->
    <data_writer profile_name="curbside_features_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>8192</max_samples>
          <max_instances>2048</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><nanosec>10000000</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>

    <!-- features, service side. Instances: a slot per live vehicle (max_vehicles, 2048) plus 64
         newcomer buckets shared by ids that find every slot held by a vehicle seen within
         vehicle_idle_ms (curbsided takes max_instances - max_vehicles as the bucket count;
         dds/instance_slots.hpp). Fast DDS 2.9 never evicts an instance whose writer is alive, so
         with one instance per id a writer inventing ids could lock new vehicles out; here new
         ids at worst wait in the buckets.
         KEEP_LAST 4 per instance is the first shedding stage: while the receive thread is backed
         off, newer frames replace the oldest of the same vehicle (the service counts frame_seq
         gaps as `skipped`). PREALLOCATED payloads of the largest valid FeatureFrame (75 KB)
         make a hard size cap: the middleware drops a larger sample before copying it. Worst
         case, every history full: 8448 x 75 KB, about 630 MB; normally a handful
         (docs/idl.md, "Limits"). -->
    <data_reader profile_name="curbside_features_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>8448</max_samples>
          <max_instances>2112</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>

    <!-- intent, service side: RELIABLE VOLATILE (an old answer is worthless to a late joiner);
         KEEP_LAST 16 per vehicle so a slow planner never blocks a worker (its oldest unacked
         answers are replaced instead). deadline 100 ms per vehicle is what we offer at >= 10 Hz
         input (a reader may request >= 100 ms). Liveliness MANUAL_BY_TOPIC, lease 1 s: the
         service asserts it every 250 ms only while all workers make progress, so a planner
         detects a hung service as well as a dead one within a lease. max_instances bounds the
         vehicles one writer registers: curbsided replaces the writer when the vehicles admitted
         since it started reach max_instances - max_vehicles (so it must be >= 2 x max_vehicles;
         docs/idl.md, "Instance lifecycle"). A heartbeat every 100 ms, as for the features
         writer: an answer lost in transport holds back every later answer to that planner
         until it is repaired. -->
    <data_writer profile_name="curbside_intent_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>131072</max_samples>
          <max_instances>8192</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><nanosec>1000000</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><nanosec>100000000</nanosec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
        </liveliness>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>


    <!-- intent, client side (planner): matches the writer; requests liveliness with the same
         1 s lease (MANUAL_BY_TOPIC) and a 1 s deadline per vehicle (any reader deadline >= the
         offered 100 ms matches). Room for as many vehicles as one intent writer registers before
         curbsided replaces it (4 x max_vehicles = 8192 at the defaults): the old writer's
         instances are freed here when it leaves (docs/idl.md, "Instance lifecycle"). -->
    <data_reader profile_name="curbside_intent_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>131072</max_samples>
          <max_instances>8192</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <deadline><period><sec>1</sec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- intent, client side, high availability (docs/deploy.md): curbside_intent_reader with
         EXCLUSIVE ownership, for a shard served by a primary and standbys started with
         ownership_strength. OWNERSHIP kinds must be equal to match, so this reader matches only
         EXCLUSIVE intent writers and curbside_intent_reader only SHARED ones. Per vehicle the
         reader keeps the strongest writer whose 1 s MANUAL_BY_TOPIC lease is alive; when it
         expires (primary dead or hung), the next strongest takes over. -->
    <data_reader profile_name="curbside_intent_reader_exclusive">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>131072</max_samples>
          <max_instances>8192</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <deadline><period><sec>1</sec></period></deadline>
        <liveliness>
          <kind>MANUAL_BY_TOPIC</kind>
          <lease_duration><sec>1</sec></lease_duration>
        </liveliness>
      </qos>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_reader>

    <!-- intent, test side: keeps up to 2000 answers per vehicle so a test that reads after a
         burst, slowed by a sanitizer, still sees every answer the writer kept; room for the
         thousands of vehicles of the intake tests (bounds only: it grows on demand). -->
    <data_reader profile_name="curbside_intent_test_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16384000</max_samples>
          <max_instances>8192</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>

    <!-- ROS 2 mirror (unkeyed, one instance): RELIABLE VOLATILE KEEP_LAST 64 is compatible with
         a ROS 2 subscription's default QoS (reliable, volatile, keep last 10). A heartbeat every
         100 ms, as for the intent writer. -->
    <data_writer profile_name="curbside_intent_ros2_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><nanosec>1000000</nanosec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>PREALLOCATED_WITH_REALLOC</historyMemoryPolicy>
    </data_writer>
    <data_reader profile_name="curbside_intent_ros2_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1000</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>

    <!-- status: TRANSIENT_LOCAL KEEP_LAST 1 per instance, so a planner that starts later gets
         the current state at once (tells "no pedestrians" from "service down"). -->
    <data_writer profile_name="curbside_status_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>1</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="curbside_status_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>2048</max_samples>
          <max_instances>64</max_instances>
          <max_samples_per_instance>32</max_samples_per_instance>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
      </qos>
    </data_reader>

    <!-- control (operator commands): RELIABLE VOLATILE, a short history; a command sent
         before the service exists is not replayed. -->
    <data_writer profile_name="curbside_control_writer">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_writer>
    <data_reader profile_name="curbside_control_reader">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>8</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
    </data_reader>
    <!-- features, test side: like curbside_features_writer but with room for 2000 frames per
         vehicle, so a test burst is never thinned on the client side before the service saw it,
         and for the thousands of vehicle ids of the intake tests (bounds only). -->
    <data_writer profile_name="curbside_features_test_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2000</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>16384000</max_samples>
          <max_instances>8192</max_instances>
          <max_samples_per_instance>2000</max_samples_per_instance>
          <allocated_samples>256</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind><max_blocking_time><sec>5</sec></max_blocking_time></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
      </times>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_writer>
    <!-- features, service side, small bounds for the overload test: the same policy as
         curbside_features_reader with 16 instances x 4 frames, so the history reaches its bound
         (and the resident set its plateau) within seconds. The test runs it with
         max_vehicles 12: 12 vehicle slots and 4 newcomer buckets. -->
    <data_reader profile_name="curbside_features_reader_small">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>64</max_samples>
          <max_instances>16</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance>
          <allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>PREALLOCATED</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
