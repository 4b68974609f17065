/* gmi's C ABI in one program: load a model, describe it, synthesize the motion for a control
 * vector into buffers of our own, print its reliability, and write it into a folder we name:
 *   motion.bvh     the motion as BVH (what `gmi synth MODEL --at C -o motion.bvh` writes)
 *   positions.csv  frame,joint,x,y,z: every joint's global position, every frame
 *
 * Usage: gmi_example_synth MODEL.gmi OUT_FOLDER [C1,C2,...]   (default: the bounds' centre)
 * Example:
 *   gmi generate reach -o fam && gmi build fam/reach.toml -o reach.gmi
 *   gmi_example_synth reach.gmi out 120,90
 * Build: cc synth.c $(pkg-config --cflags --libs gmi), or CMake: find_package(gmi), gmi::gmi_c.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <gmi/gmi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int fail(const char* what, gmi_status status) {
  fprintf(stderr, "gmi_example_synth: %s: %s (%s)\n", what, gmi_last_error(),
          gmi_status_name(status));
  return 1;
}

/* Reads "c1,c2,..." into control (dimension entries); 0 on a malformed list. */
static int parse_control(const char* text, double* control, int dimension) {
  const char* p = text;
  for (int d = 0; d < dimension; ++d) {
    char* end = NULL;
    control[d] = strtod(p, &end);
    if (end == p) return 0;
    if (d + 1 < dimension && *end != ',') return 0;
    p = end + 1;
    if (d + 1 == dimension && *end != '\0') return 0;
  }
  return 1;
}

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4) {
    fprintf(stderr, "usage: %s MODEL.gmi OUT_FOLDER [C1,C2,...]\n", argv[0]);
    return 2;
  }
  gmi_model* model = NULL;
  gmi_status status = gmi_model_load(argv[1], &model);
  if (status != GMI_OK) return fail("loading the model", status);

  const int D = gmi_model_dimension(model), J = gmi_model_joints(model);
  printf("gmi %s: model '%s', %d samples, %d joints (up %c), %g fps\n", gmi_version(),
         gmi_model_name(model), gmi_model_samples(model), J, gmi_model_up_axis(model),
         gmi_model_frame_rate(model));
  double* lower = malloc(sizeof(double) * (size_t)D);
  double* upper = malloc(sizeof(double) * (size_t)D);
  double* control = malloc(sizeof(double) * (size_t)D);
  if (!lower || !upper || !control) return 1;
  gmi_model_bounds(model, lower, upper);
  for (int d = 0; d < D; ++d) {
    const char* unit = gmi_model_axis_unit(model, d);
    printf("axis %s%s%s%s: %g .. %g\n", gmi_model_axis_name(model, d), *unit ? " [" : "", unit,
           *unit ? "]" : "", lower[d], upper[d]);
    control[d] = 0.5 * (lower[d] + upper[d]);
  }
  if (argc == 4 && !parse_control(argv[3], control, D)) {
    fprintf(stderr, "gmi_example_synth: the control '%s' is not %d comma-separated numbers\n",
            argv[3], D);
    return 2;
  }

  gmi_synth* synth = NULL;
  status = gmi_synth_create(model, &synth);
  if (status != GMI_OK) return fail("creating a synthesizer", status);
  int frames = 0;
  status = gmi_synth_frame_count(synth, control, &frames);
  if (status != GMI_OK) return fail("the control", status);

  /* Our buffers: quaternions (x, y, z, w), local translations, global positions. */
  const size_t poses = (size_t)frames * (size_t)J;
  double* rotations = malloc(sizeof(double) * 4 * poses);
  double* translations = malloc(sizeof(double) * 3 * poses);
  double* positions = malloc(sizeof(double) * 3 * poses);
  if (!rotations || !translations || !positions) return 1;
  unsigned flags = 0;
  status = gmi_synthesize(synth, control, frames, rotations, translations, positions, &frames,
                          &flags);
  if (status != GMI_OK) return fail("synthesizing", status);
  double rho = 0;
  status = gmi_synth_rho(synth, control, &rho, NULL);
  if (status != GMI_OK) return fail("rho", status);

  if (mkdir(argv[2], 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, "gmi_example_synth: cannot create %s: %s\n", argv[2], strerror(errno));
    return 1;
  }
  const size_t n = strlen(argv[2]) + 32;
  char* path = malloc(n);
  if (!path) return 1;
  snprintf(path, n, "%s/motion.bvh", argv[2]);
  status = gmi_write_bvh(model, path, frames, rotations, translations);
  if (status != GMI_OK) return fail("writing the BVH", status);
  snprintf(path, n, "%s/positions.csv", argv[2]);
  FILE* csv = fopen(path, "w");
  if (!csv) {
    fprintf(stderr, "gmi_example_synth: cannot write %s: %s\n", path, strerror(errno));
    return 1;
  }
  fprintf(csv, "frame,joint,x,y,z\n");
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < J; ++j) {
      const double* p = positions + 3 * ((size_t)f * (size_t)J + (size_t)j);
      fprintf(csv, "%d,%s,%.17g,%.17g,%.17g\n", f, gmi_model_joint_name(model, j), p[0], p[1],
              p[2]);
    }
  if (fclose(csv) != 0) {
    fprintf(stderr, "gmi_example_synth: cannot write %s\n", path);
    return 1;
  }

  printf("wrote %s/motion.bvh and positions.csv: %d frames%s\n", argv[2], frames,
         (flags & GMI_FLAG_LENGTH_CLAMPED) ? " (length clamped)" : "");
  printf("reliability rho = %.4f (%.17g)\n", rho, rho);

  free(path);
  free(positions);
  free(translations);
  free(rotations);
  free(control);
  free(upper);
  free(lower);
  gmi_synth_free(synth);
  gmi_model_free(model);
  return 0;
}
