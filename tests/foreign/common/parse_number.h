/* parse_number: the unsigned numbers of both foreign programs' options and scripts, refused
 * whole (no sign, no trailing text, no overflow) rather than read in part.
 *   uint32_t ms;
 *   if (!parse_u32(argv[i], &ms)) usage();
 * Thread safety: pure functions (errno is thread-local). */
#ifndef CURBSIDE_FOREIGN_PARSE_NUMBER_H
#define CURBSIDE_FOREIGN_PARSE_NUMBER_H

#include <stdbool.h>
#include <stdint.h>

/* `s` in `base` (10 or 16), at most `max`, into *out. */
bool parse_unsigned(const char* s, int base, uint64_t max, uint64_t* out);
/* A decimal number of at most `max`. */
bool parse_u32_max(const char* s, uint32_t max, uint32_t* out);
/* A decimal uint32_t. */
bool parse_u32(const char* s, uint32_t* out);

#endif
