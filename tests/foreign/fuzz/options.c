/* options: see options.h. */
#include "options.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../common/parse_number.h"

static void usage(void) {
  printf(
      "curbside-foreign-fuzz: a Cyclone DDS participant that sends malformed and hostile samples to curbsided\n"
      "  --schema-hash HEX       FeatureSchema::hash() of the served model (required)\n"
      "  --dims A,P,S            the model's attention, positional, situational sizes (required)\n"
      "  --domain N              DDS domain id (default: $CURBSIDE_DDS_DOMAIN)\n"
      "  --count N               malformed samples (default 100000)\n"
      "  --rate HZ               samples per second, all kinds together (default 4000)\n"
      "  --seed S                (default 1)\n"
      "  --only a,b              malformed categories: xcdr2 encap oversize huge_length truncated random mutated "
      "control\n"
      "                          (default all; 'none' sends only well-formed samples)\n"
      "  --wellformed-every K    one well-formed dds_write after every K malformed (default 8; 0: none)\n"
      "  --wellformed a,b        well-formed kinds: valid extreme seq_jump stamps (default all)\n"
      "  --large N               samples of 64 KiB..1 MiB among the malformed (default 32)\n"
      "  --vehicles N            distinct fuzz vehicle ids, cycled (default 10000)\n"
      "  --first-vehicle ID      first fuzz vehicle id (default 1000)\n"
      "  --protect-vehicle ID    a vehicle id never sent (default 1)\n"
      "  --expect-publishers N   before sending, wait until the service's status counts N features writers (default "
      "0)\n"
      "  --match-timeout-ms MS   (default 30000)\n"
      "  --settle-ms MS          read answers this long after the last write (default 3000)\n"
      "  --max-seconds S         hard bound on the sending phase (default 240)\n"
      "  --progress-s S          print progress and the service's counters every S seconds (default 0: never)\n"
      "Needs CYCLONEDDS_URI naming a loopback-only configuration (tests/foreign/cyclone_loopback.xml).\n");
}

/* A comma-separated subset of `names` (n of them) into `on`; "none" selects nothing. */
static bool parse_list(const char* flag, const char* list, const char* const* names, int n, bool* on) {
  memset(on, 0, (size_t)n * sizeof on[0]);
  if (strcmp(list, "none") == 0) return true;
  char copy[256];
  snprintf(copy, sizeof copy, "%s", list);
  for (char* tok = strtok(copy, ","); tok != NULL; tok = strtok(NULL, ",")) {
    int k = 0;
    while (k < n && strcmp(tok, names[k]) != 0) ++k;
    if (k == n) {
      fprintf(stderr, "curbside-foreign-fuzz: %s: no category '%s'\n", flag, tok);
      return false;
    }
    on[k] = true;
  }
  return true;
}

bool fuzz_options_parse(int argc, char** argv, fuzz_options* o) {
  memset(o, 0, sizeof *o);
  o->domain = -1;
  o->count = 100000;
  o->rate_hz = 4000;
  o->seed = 1;
  for (int k = 0; k < MK_COUNT; ++k) o->only[k] = true;
  for (int k = 0; k < WK_COUNT; ++k) o->wellformed[k] = true;
  o->wellformed_every = 8;
  o->large = 32;
  o->vehicles = 10000;
  o->first_vehicle = 1000;
  o->protect_vehicle = 1;
  o->match_timeout_ms = 30000;
  o->settle_ms = 3000;
  o->max_seconds = 240;
  const char* env_domain = getenv("CURBSIDE_DDS_DOMAIN");
  uint64_t v = 0;
  if (env_domain != NULL && parse_unsigned(env_domain, 10, UINT64_MAX, &v) && v <= 232) o->domain = (int32_t)v;
  bool have_hash = false, have_dims = false;
  for (int i = 1; i < argc; ++i) {
    const char* flag = argv[i];
    if (strcmp(flag, "--help") == 0) {
      usage();
      exit(0);
    }
    if (i + 1 >= argc) {
      fprintf(stderr, "curbside-foreign-fuzz: %s needs a value (--help)\n", flag);
      return false;
    }
    const char* val = argv[++i];
    bool ok = true;
    if (strcmp(flag, "--domain") == 0) {
      ok = parse_unsigned(val, 10, UINT64_MAX, &v) && v <= 232;
      o->domain = (int32_t)v;
    } else if (strcmp(flag, "--schema-hash") == 0) {
      ok = parse_unsigned(strncmp(val, "0x", 2) == 0 ? val + 2 : val, 16, UINT64_MAX, &o->schema.hash);
      have_hash = ok;
    } else if (strcmp(flag, "--dims") == 0) {
      ok = sscanf(val, "%" SCNu32 ",%" SCNu32 ",%" SCNu32, &o->schema.dims[0], &o->schema.dims[1],
                  &o->schema.dims[2]) == 3 &&
           o->schema.dims[0] <= 96 && o->schema.dims[1] <= 96 && o->schema.dims[2] <= 96;
      have_dims = ok;
    } else if (strcmp(flag, "--count") == 0) {
      ok = parse_unsigned(val, 10, UINT64_MAX, &o->count);
    } else if (strcmp(flag, "--rate") == 0) {
      o->rate_hz = strtod(val, NULL);
      ok = o->rate_hz > 0;
    } else if (strcmp(flag, "--seed") == 0) {
      ok = parse_unsigned(val, 10, UINT64_MAX, &o->seed);
    } else if (strcmp(flag, "--only") == 0) {
      ok = parse_list(flag, val, malformed_names, MK_COUNT, o->only);
    } else if (strcmp(flag, "--wellformed") == 0) {
      ok = parse_list(flag, val, wellformed_names, WK_COUNT, o->wellformed);
    } else if (strcmp(flag, "--wellformed-every") == 0) {
      ok = parse_u32(val, &o->wellformed_every);
    } else if (strcmp(flag, "--large") == 0) {
      ok = parse_u32(val, &o->large);
    } else if (strcmp(flag, "--vehicles") == 0) {
      ok = parse_u32(val, &o->vehicles) && o->vehicles > 0;
    } else if (strcmp(flag, "--first-vehicle") == 0) {
      ok = parse_u32(val, &o->first_vehicle);
    } else if (strcmp(flag, "--protect-vehicle") == 0) {
      ok = parse_u32(val, &o->protect_vehicle);
    } else if (strcmp(flag, "--expect-publishers") == 0) {
      ok = parse_u32(val, &o->expect_publishers);
    } else if (strcmp(flag, "--match-timeout-ms") == 0) {
      ok = parse_u32(val, &o->match_timeout_ms);
    } else if (strcmp(flag, "--settle-ms") == 0) {
      ok = parse_u32(val, &o->settle_ms);
    } else if (strcmp(flag, "--max-seconds") == 0) {
      ok = parse_u32(val, &o->max_seconds);
    } else if (strcmp(flag, "--progress-s") == 0) {
      ok = parse_u32(val, &o->progress_s);
    } else {
      fprintf(stderr, "curbside-foreign-fuzz: unknown flag %s (--help)\n", flag);
      return false;
    }
    if (!ok) {
      fprintf(stderr, "curbside-foreign-fuzz: bad value '%s' for %s\n", val, flag);
      return false;
    }
  }
  if (!have_hash || !have_dims || o->domain < 0) {
    fprintf(
        stderr,
        "curbside-foreign-fuzz: --schema-hash, --dims and a domain (--domain or CURBSIDE_DDS_DOMAIN) are required\n");
    return false;
  }
  return true;
}
