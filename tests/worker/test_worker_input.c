/* Bounded, strict input at the library level (worker/validate.c, worker/protocol.c):
 * - wrk_json_parse_strict: one JSON value only; duplicate keys (nested too, with their
 *   path); a NUL byte; a \u0000 escape, but not an escaped backslash before "u0000";
 *   white space after the value is fine;
 * - wrk_input: a line longer than WRK_MAX_JSON_BYTES, arriving in pieces between good
 *   lines, is reported once (-3) and dropped, the lines around it come through intact,
 *   and the reader never holds much more than the cap. */
#define _GNU_SOURCE
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#include "protocol.h"
#include "../common/check.h"
#include "validate.h"

/* Number of errors of the strict parse; the first message in msg. */
static int strict(const char *text, size_t len, char *msg, size_t msglen)
{
  wrk_errlist e;
  wrk_errlist_init(&e);
  cJSON *j = wrk_json_parse_strict(text, len, &e);
  char *m = wrk_errlist_message(&e);
  snprintf(msg, msglen, "%s", m ? m : "");
  free(m);
  int n = j ? 0 : (e.count ? e.count : -1);
  cJSON_Delete(j);
  wrk_errlist_free(&e);
  return n;
}

static void check_strict(void)
{
  char m[600];
  const char *ok1 = "{\"a\":{\"b\":1},\"c\":[1,{\"d\":2}]} \n\t";
  CHECK(strict(ok1, strlen(ok1), m, sizeof m) == 0,
        "a good object with trailing white space parses (%s)", m);
  const char *d1 = "{\"a\":1,\"b\":2,\"a\":3}";
  CHECK(strict(d1, strlen(d1), m, sizeof m) == 1 && strstr(m, "a: key given more than once"),
        "top-level duplicate: %s", m);
  const char *d2 = "{\"x\":[{\"y\":{\"z\":1,\"z\":2,\"z\":3}}]}";
  CHECK(strict(d2, strlen(d2), m, sizeof m) == 1 && strstr(m, "x[0].y.z: key given more than once"),
        "nested duplicate, reported once with its path: %s", m);
  const char *t1 = "{\"a\":1} {\"a\":2}";
  CHECK(strict(t1, strlen(t1), m, sizeof m) == 1 && strstr(m, "more after the value at byte 8"),
        "two objects: %s", m);
  const char *t2 = "{\"a\":1}garbage";
  CHECK(strict(t2, strlen(t2), m, sizeof m) == 1 && strstr(m, "more after the value"),
        "trailing garbage: %s", m);
  const char n1[] = "{\"a\":\"x\0y\"}";
  CHECK(strict(n1, sizeof n1 - 1, m, sizeof m) == 1 && strstr(m, "a NUL byte at byte 7"),
        "NUL byte: %s", m);
  const char *u1 = "{\"a\":\"x\\u0000y\"}";
  CHECK(strict(u1, strlen(u1), m, sizeof m) == 1 && strstr(m, "NUL character"),
        "\\u0000 in a value: %s", m);
  const char *u2 = "{\"a\\u0000b\":1}";
  CHECK(strict(u2, strlen(u2), m, sizeof m) == 1 && strstr(m, "NUL character"),
        "\\u0000 in a key: %s", m);
  const char *u3 = "{\"a\":\"x\\\\u0000y\"}"; /* an escaped backslash, then the text u0000 */
  CHECK(strict(u3, strlen(u3), m, sizeof m) == 0,
        "an escaped backslash before u0000 is no NUL (%s)", m);
  const char *u4 = "{\"a\":\"\\u0041\"}";
  CHECK(strict(u4, strlen(u4), m, sizeof m) == 0, "other \\u escapes pass (%s)", m);
}

/* Writes a good line, an overlong line in pieces, and another good line into a pipe
 * from a child, and reads them with wrk_input. */
static void check_reader(void)
{
  int fd[2];
  if (pipe(fd) != 0) {
    CHECK(0, "pipe");
    return;
  }
  pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    char chunk[65536];
    memset(chunk, 'x', sizeof chunk);
    if (write(fd[1], "{\"a\":1}\n", 8) != 8) _exit(1);
    for (int i = 0; i < 40; i++) /* 2.6 MB: more than twice the cap */
      if (write(fd[1], chunk, sizeof chunk) != (ssize_t)sizeof chunk) _exit(1);
    if (write(fd[1], "\n{\"b\":2}\nlast", 13) != 13) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  wrk_input in;
  wrk_input_init(&in, fd[0]);
  char *line;
  int r1 = wrk_input_next(&in, &line);
  CHECK(r1 == 1 && strcmp(line, "{\"a\":1}") == 0 && in.line_len == 7, "first line intact");
  int r2 = wrk_input_next(&in, &line);
  CHECK(r2 == -3, "the overlong line is reported (%d)", r2);
  CHECK(in.cap <= 4 * (size_t)WRK_MAX_JSON_BYTES,
        "the buffer stayed bounded (%zu bytes for a 2.6 MB line)", in.cap);
  int r3 = wrk_input_next(&in, &line);
  CHECK(r3 == 1 && strcmp(line, "{\"b\":2}") == 0, "the line after it intact (%d)", r3);
  int r4 = wrk_input_next(&in, &line);
  CHECK(r4 == 1 && strcmp(line, "last") == 0, "an unterminated last line at EOF");
  CHECK(wrk_input_next(&in, &line) == 0, "then EOF");
  wrk_input_free(&in);
  close(fd[0]);
  waitpid(pid, NULL, 0);
}

int main(void)
{
  check_strict();
  check_reader();
  CHECK(strcmp(wrk_err_name(WRK_ERR_BAD_INPUT), "bad_input") == 0 &&
            strcmp(wrk_err_name(WRK_ERR_NUMERICAL), "numerical") == 0 &&
            strcmp(wrk_err_name(WRK_ERR_PHYSICAL), "physical") == 0 &&
            strcmp(wrk_err_name(WRK_ERR_IO), "io") == 0 &&
            strcmp(wrk_err_name(WRK_ERR_TIMEOUT), "timeout") == 0 &&
            strcmp(wrk_err_name(WRK_ERR_INTERNAL), "internal") == 0 &&
            strcmp(wrk_err_name((wrk_err)99), "unknown") == 0,
        "wrk_err_name pairs every kind with its protocol name");
  return check_done();
}
