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
         is TRANSIENT_LOCAL, which the library documents as blocking rather than discarding. -->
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
        <durability><kind>VOLATILE</kind></durability>
      </qos>
      <historyMemoryPolicy>DYNAMIC_REUSABLE</historyMemoryPolicy>
    </data_reader>
  </profiles>
</dds>
