/* libFuzzer: the campaign spec parser (sch_spec_parse: NaN quoting, validation with JSON
 * paths, grid enumeration, canonical jobs and ids). Grids are capped at 2000 points so
 * that a legal large grid costs no time. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sch.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size > 65536) return 0;
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  sch_spec_set_max_points(2000);
  sch_campaign c;
  char err[1024];
  for (int ref = 0; ref < 2; ref++)
    if (sch_spec_parse(text, "fuzz.json", ref, &c, err, sizeof err) == 0) sch_campaign_free(&c);
  free(text);
  return 0;
}
