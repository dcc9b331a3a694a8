/* The worker's protocol (schemas/protocol.md): one JSON object per line. Only protocol
 * lines go to stdout; diagnostics go to stderr. */
#ifndef RUBBLE_WRK_PROTOCOL_H
#define RUBBLE_WRK_PROTOCOL_H

#include <stddef.h>
#include <cjson/cJSON.h>

/* Exit codes (sysexits.h), README "Exit codes". */
enum {
  WRK_EXIT_OK = 0,        /* EOF or shutdown after finishing the current job */
  WRK_EXIT_BADINPUT = 65, /* by-hand run: the job is invalid or the physics failed */
  WRK_EXIT_NOINPUT = 66,  /* by-hand run: the job file cannot be read */
  WRK_EXIT_INTERNAL = 70, /* internal error */
  WRK_EXIT_IO = 74,       /* I/O error */
  WRK_EXIT_TEMPFAIL = 75  /* SIGTERM/EOF/max_wall mid-job: checkpointed, rerun resumes */
};

/* Writes obj as one line on stdout and flushes. Returns 0, -1 on a write error. */
int wrk_proto_emit(const cJSON *obj);
/* {"type":"progress","job":id,"t":s,"step":n,"fraction":f,"eta_s":s,"eta_kind":k}, k one
 * of "end", "cap" (an upper bound) and "unknown" (schemas/protocol.md). */
int wrk_proto_progress(const char *job, double t, long step, double fraction, double eta_s,
                       const char *eta_kind);
/* The kinds of error a job can end in (schemas/protocol.md), paired with their protocol
 * names by wrk_err_name. WRK_ERR_STOPPED is internal: the job was stopped (SIGTERM, EOF)
 * and is never reported as an error line. */
typedef enum wrk_err {
  WRK_ERR_BAD_INPUT = 0, /* the job is invalid or cannot be what it claims */
  WRK_ERR_NUMERICAL,     /* the physics failed (a blow-up, an overlap guard) */
  WRK_ERR_PHYSICAL,      /* the body cannot hold the state asked for (a spin beyond its
                          * strength): a physical outcome, not a numerical failure */
  WRK_ERR_IO,            /* a file could not be written or read */
  WRK_ERR_TIMEOUT,       /* run.max_wall spent: checkpointed */
  WRK_ERR_INTERNAL,      /* out of memory, a broken invariant */
  WRK_ERR_STOPPED        /* stopped on request: not an error line */
} wrk_err;

/* "bad_input", "numerical", "physical", "io", "timeout", "internal", "stopped"; "unknown" otherwise. */
const char *wrk_err_name(wrk_err e);

/* {"type":"error","job":id,"kind":wrk_err_name(kind),"message":msg[,"errors":[...]]};
 * errors may be NULL (it is copied). job may be NULL (a line that named no job). */
int wrk_proto_error(const char *job, wrk_err kind, const char *message, const cJSON *errors);

/* A line reader on a file descriptor that can also be polled without blocking, so that
 * a running job notices EOF on stdin (the scheduler died or closed the pipe). */
typedef struct wrk_input {
  int fd;
  char *buf;
  size_t len, cap;
  size_t consumed; /* bytes of the line handed out last */
  size_t line_len; /* length of the line handed out last (it may hold NUL bytes) */
  int eof;
  int skipping;     /* inside a line longer than the cap: dropped up to its newline */
  size_t skip_from; /* where that line's next bytes land in buf */
  int overlong;     /* such lines ended: wrk_input_next reports each once */
  int drain;        /* EOF came after a "shutdown" line: the current job finishes */
} wrk_input;

void wrk_input_init(wrk_input *in, int fd);
void wrk_input_free(wrk_input *in);
/* Next complete line (NUL-terminated, without the newline; in->line_len bytes) in *line,
 * valid until the next call. Returns 1 with a line, 0 at EOF (a last unterminated line is
 * returned first), -1 on a read error, -2 when interrupted by a signal (the caller checks
 * its flags and calls again), -3 for a line longer than WRK_MAX_JSON_BYTES (validate.h),
 * which is dropped without being held in memory. */
int wrk_input_next(wrk_input *in, char **line);
/* Reads whatever is available without blocking; returns 1 once EOF has been seen, unless
 * a "shutdown" line came before it (then the current job is finished first). */
int wrk_input_poll(wrk_input *in);

#endif
