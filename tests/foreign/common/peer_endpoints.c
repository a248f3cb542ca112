/* peer_endpoints: see peer_endpoints.h. */
#include "peer_endpoints.h"

dds_return_t peer_reader_create(dds_entity_t participant, const dds_topic_descriptor_t* desc, const char* topic,
                                bool transient_local, int32_t depth, dds_entity_t* out) {
  const dds_entity_t t = dds_create_topic(participant, desc, topic, NULL, NULL);
  if (t < 0) return t;
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  if (depth > 0) {
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  } else {
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  }
  /* Fast DDS 2.9 speaks XCDR1 only. */
  dds_qset_data_representation(q, 1, (dds_data_representation_id_t[]){DDS_DATA_REPRESENTATION_XCDR1});
  *out = dds_create_reader(participant, t, q, NULL);
  dds_delete_qos(q);
  return *out < 0 ? *out : 0;
}

bool peer_reader_matched(dds_entity_t reader) {
  dds_subscription_matched_status_t s;
  return dds_get_subscription_matched_status(reader, &s) == 0 && s.current_count > 0;
}

bool peer_writer_matched(dds_entity_t writer) {
  dds_publication_matched_status_t s;
  return dds_get_publication_matched_status(writer, &s) == 0 && s.current_count > 0;
}
