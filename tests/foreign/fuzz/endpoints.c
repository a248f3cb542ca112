/* endpoints: see endpoints.h. */
#include "endpoints.h"
#include "../common/peer_endpoints.h"

#include <stdio.h>
#include <string.h>

#include "curbside.h"
#include "raw_sertype.h"

static dds_qos_t* writer_qos(bool keep_all) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(5));
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  if (keep_all) {
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  } else {
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  }
  dds_qset_data_representation(q, 1, (dds_data_representation_id_t[]){DDS_DATA_REPRESENTATION_XCDR1});
  return q;
}

static dds_entity_t raw_writer(dds_entity_t pp, const char* topic_name, const char* type_name, bool keyed,
                               const struct ddsi_sertype** type_out) {
  struct ddsi_sertype* st = raw_sertype_new(type_name, keyed);
  if (st == NULL) return DDS_RETCODE_OUT_OF_RESOURCES;
  const dds_entity_t topic = dds_create_topic_sertype(pp, topic_name, &st, NULL, NULL, NULL);
  if (topic < 0) return topic; /* (the sertype leaks: the program is about to exit) */
  *type_out = st;
  dds_qos_t* q = writer_qos(true);
  const dds_entity_t w = dds_create_writer(pp, topic, q, NULL);
  dds_delete_qos(q);
  return w;
}

static dds_return_t check(const char* what, dds_entity_t e) {
  if (e < 0) fprintf(stderr, "curbside-foreign-fuzz: %s: %s\n", what, dds_strretcode(e));
  return e < 0 ? e : 0;
}

dds_return_t endpoints_create(int32_t domain, uint32_t watch_vehicle, fuzz_endpoints* e) {
  memset(e, 0, sizeof *e);
  e->participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  dds_return_t rc = check("participant", e->participant);
  if (rc != 0) return rc;
  e->features_topic =
      dds_create_topic(e->participant, &curbside_msg_FeatureFrame_desc, "curbside/features", NULL, NULL);
  if ((rc = check("features topic", e->features_topic)) != 0) return rc;
  dds_qos_t* q = writer_qos(false);
  e->typed_features = dds_create_writer(e->participant, e->features_topic, q, NULL);
  dds_delete_qos(q);
  if ((rc = check("typed features writer", e->typed_features)) != 0) return rc;
  e->raw_features =
      raw_writer(e->participant, "curbside/features", "curbside::msg::FeatureFrame", true, &e->raw_features_type);
  if ((rc = check("raw features writer", e->raw_features)) != 0) return rc;
  e->raw_control =
      raw_writer(e->participant, "curbside/control", "curbside::msg::ControlRequest", false, &e->raw_control_type);
  if ((rc = check("raw control writer", e->raw_control)) != 0) return rc;
  rc = answer_readers_create(e->participant, watch_vehicle, &e->answers);
  if (rc != 0) fprintf(stderr, "curbside-foreign-fuzz: answer readers: %s\n", dds_strretcode(rc));
  return rc;
}

void endpoints_delete(fuzz_endpoints* e) {
  if (e->participant > 0) dds_delete(e->participant);
  e->participant = 0;
}

bool endpoints_wait_matched(fuzz_endpoints* e, uint32_t expect_publishers, uint32_t timeout_ms) {
  for (uint32_t waited = 0; waited <= timeout_ms; waited += 20) {
    answer_readers_poll(&e->answers);
    const bool all = peer_writer_matched(e->raw_features) && peer_writer_matched(e->typed_features) &&
                     peer_writer_matched(e->raw_control) && answer_readers_matched(&e->answers);
    const bool counted =
        expect_publishers == 0 ||
        (e->answers.stats.have_status && e->answers.stats.last_status.features_publishers >= expect_publishers);
    if (all && counted) return true;
    dds_sleepfor(DDS_MSECS(20));
  }
  fprintf(stderr,
          "curbside-foreign-fuzz: not matched after %u ms (raw features %d, typed features %d, control %d, readers %d, "
          "service counts %u features writers, expected %u)\n",
          timeout_ms, peer_writer_matched(e->raw_features), peer_writer_matched(e->typed_features),
          peer_writer_matched(e->raw_control), answer_readers_matched(&e->answers),
          e->answers.stats.have_status ? e->answers.stats.last_status.features_publishers : 0u, expect_publishers);
  return false;
}
