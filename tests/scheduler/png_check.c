/* png_check FILE W H: the file starts with the PNG signature, its IHDR says W x H, and
 * cairo decodes it to a W x H surface. Exit 0 when all three hold. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo.h>

int main(int argc, char **argv)
{
  if (argc != 4) {
    fprintf(stderr, "usage: png_check FILE WIDTH HEIGHT\n");
    return 2;
  }
  int w = atoi(argv[2]), h = atoi(argv[3]);
  unsigned char hd[24];
  FILE *f = fopen(argv[1], "rb");
  if (!f || fread(hd, 1, 24, f) != 24) {
    fprintf(stderr, "png_check: %s: cannot read 24 bytes\n", argv[1]);
    return 1;
  }
  fclose(f);
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (memcmp(hd, sig, 8) || memcmp(hd + 12, "IHDR", 4)) {
    fprintf(stderr, "png_check: %s: no PNG signature / IHDR\n", argv[1]);
    return 1;
  }
  int iw = (hd[16] << 24) | (hd[17] << 16) | (hd[18] << 8) | hd[19];
  int ih = (hd[20] << 24) | (hd[21] << 16) | (hd[22] << 8) | hd[23];
  cairo_surface_t *s = cairo_image_surface_create_from_png(argv[1]);
  int ok = cairo_surface_status(s) == CAIRO_STATUS_SUCCESS;
  int cw = ok ? cairo_image_surface_get_width(s) : -1,
      ch = ok ? cairo_image_surface_get_height(s) : -1;
  cairo_surface_destroy(s);
  printf("png_check: IHDR %d x %d, decoded %s %d x %d, expected %d x %d\n", iw, ih,
         ok ? "ok" : "FAILED", cw, ch, w, h);
  return ok && iw == w && ih == h && cw == w && ch == h ? 0 : 1;
}
