#include "engine.h"

const char *eng_status_name(eng_status s)
{
  switch (s) {
  case ENG_OK: return "ok";
  case ENG_ERR_CONFIG: return "bad configuration";
  case ENG_ERR_TIMESTEP: return "time step too large";
  case ENG_ERR_NOMEM: return "out of memory";
  case ENG_ERR_NUMERICAL: return "numerical failure";
  case ENG_ERR_STATE: return "invalid state";
  case ENG_ERR_PHYSICAL: return "physically impossible state";
  case ENG_STOPPED: return "stopped";
  }
  return "unknown status";
}
