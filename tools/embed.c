/* Build-time helper: turns a text file into C source holding it as one NUL-terminated
 * string, so the installed binaries need no data files (schemas/schema.sql,
 * schemas/job.schema.json, the demo campaign). The output declares the symbol before
 * defining it: compile it on its own, or include it from exactly one file.
 * usage: embed SYMBOL INPUT OUTPUT */
#include <stdio.h>

int main(int argc, char **argv)
{
  if (argc != 4) {
    fprintf(stderr, "usage: embed SYMBOL INPUT OUTPUT\n");
    return 2;
  }
  FILE *in = fopen(argv[2], "rb");
  if (!in) {
    perror(argv[2]);
    return 1;
  }
  FILE *out = fopen(argv[3], "wb");
  if (!out) {
    perror(argv[3]);
    fclose(in);
    return 1;
  }
  fprintf(out, "/* generated from %s by tools/embed.c; do not edit */\n", argv[2]);
  fprintf(out, "extern const char %s[];\nconst char %s[] = {\n", argv[1], argv[1]);
  int c;
  size_t n = 0;
  while ((c = fgetc(in)) != EOF) fprintf(out, "%d,%s", c, (++n % 20) ? "" : "\n");
  fprintf(out, "0};\n");
  int bad = ferror(in);
  fclose(in);
  return (fclose(out) || bad) ? 1 : 0;
}
