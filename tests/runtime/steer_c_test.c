/* The steering controller through the C ABI, as a C program (the lead runs it under ASan too):
 * a walk model steered for ten seconds at 60 fps under a swinging heading, two controllers under
 * the same inputs giving the same poses bit for bit, a non-finite control refused with the state
 * kept, reset, a 90-degree turn with and without the orientation warp, and a model without gait
 * windows refused by name.
 * Usage: steer_c_test WALK_MODEL REACH_MODEL */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gmi/gmi.h"

static int failures = 0;
#define CHECK(cond, ...)                                                 \
  do {                                                                   \
    if (!(cond)) {                                                       \
      ++failures;                                                        \
      fprintf(stderr, "%s:%d: failed: %s: ", __FILE__, __LINE__, #cond); \
      fprintf(stderr, __VA_ARGS__);                                      \
      fprintf(stderr, "\n");                                             \
    }                                                                    \
  } while (0)

int main(int argc, char** argv) {
  if (argc != 3) {
    fprintf(stderr, "usage: steer_c_test WALK_MODEL REACH_MODEL\n");
    return 2;
  }
  gmi_model* walk = NULL;
  gmi_model* reach = NULL;
  CHECK(gmi_model_load(argv[1], &walk) == GMI_OK, "%s", gmi_last_error());
  CHECK(gmi_model_load(argv[2], &reach) == GMI_OK, "%s", gmi_last_error());
  if (!walk || !reach) return 1;
  const int joints = gmi_model_joints(walk);
  double* rot_a = calloc((size_t)joints * 4, sizeof(double));
  double* rot_b = calloc((size_t)joints * 4, sizeof(double));
  double* pos = calloc((size_t)joints * 3, sizeof(double));
  double root[7], start_root[7];

  gmi_steer* a = NULL;
  gmi_steer* b = NULL;
  CHECK(gmi_steer_create(walk, 10, -20, 30, 0, GMI_STEER_AXES, 0, 0, &a) == GMI_OK, "%s",
        gmi_last_error());
  CHECK(gmi_steer_create(walk, 10, -20, 30, 0, GMI_STEER_AXES, 0, 0, &b) == GMI_OK, "%s",
        gmi_last_error());
  if (!a || !b) return 1;
  CHECK(gmi_steer_pose(a, NULL, NULL, NULL, start_root) == GMI_OK, "%s", gmi_last_error());
  CHECK(fabs(start_root[0] - 10) < 1e-9 && fabs(start_root[2] + 20) < 1e-9,
        "starts at (%g, %g), not (10, -20)", start_root[0], start_root[2]);
  int switches = 0, identical = 1;
  double rho_min = 1;
  for (int f = 0; f < 600; ++f) {
    const double t = f / 60.0;
    const double heading = 30 + 90 * sin(t);
    double rho = -1;
    unsigned flags = 0;
    CHECK(gmi_steer_advance(a, 1.0 / 60, GMI_STEER_HEADING_SPEED, heading, 100, &rho, &flags) ==
              GMI_OK,
          "%s", gmi_last_error());
    CHECK(
        gmi_steer_advance(b, 1.0 / 60, GMI_STEER_HEADING_SPEED, heading, 100, NULL, NULL) == GMI_OK,
        "%s", gmi_last_error());
    CHECK(rho >= 0 && rho <= 1, "rho %g", rho);
    if (rho < rho_min) rho_min = rho;
    if (flags & GMI_STEER_FLAG_SWITCHED) ++switches;
    gmi_steer_pose(a, rot_a, NULL, pos, root);
    gmi_steer_pose(b, rot_b, NULL, NULL, NULL);
    if (memcmp(rot_a, rot_b, (size_t)joints * 4 * sizeof(double)) != 0) identical = 0;
    for (int j = 0; j < joints; ++j) {
      const double* q = rot_a + 4 * j;
      const double n = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
      if (!(fabs(n - 1) < 1e-9)) {
        CHECK(0, "frame %d joint %d: |q|^2 = %g", f, j, n);
        break;
      }
      if (!isfinite(pos[3 * j]) || !isfinite(pos[3 * j + 1]) || !isfinite(pos[3 * j + 2])) {
        CHECK(0, "frame %d joint %d: position not finite", f, j);
        break;
      }
    }
  }
  CHECK(identical, "two controllers under the same inputs differ");
  CHECK(switches >= 8, "%d windows in 10 s (a window per stride of about 1.1 s)", switches);
  const double walked = hypot(root[0] - start_root[0], root[2] - start_root[2]);
  CHECK(walked > 300, "walked %g cm in 10 s", walked);
  CHECK(fabs(gmi_steer_time(a) - 10) < 1e-9, "time %g", gmi_steer_time(a));

  /* A non-finite control: refused, nothing changed. */
  gmi_steer_pose(a, rot_a, NULL, NULL, NULL);
  CHECK(gmi_steer_advance(a, 1.0 / 60, GMI_STEER_TARGET, NAN, 0, NULL, NULL) == GMI_ERROR_ARGUMENT,
        "NaN accepted");
  CHECK(strstr(gmi_last_error(), "is not finite") != NULL, "message: %s", gmi_last_error());
  CHECK(gmi_steer_advance(a, INFINITY, GMI_STEER_AXES, 200, 0, NULL, NULL) == GMI_ERROR_ARGUMENT,
        "dt = inf accepted");
  CHECK(gmi_steer_advance(a, 1.0 / 60, 7, 200, 0, NULL, NULL) == GMI_ERROR_ARGUMENT,
        "kind 7 accepted");
  /* Declared axes: this model has none (forward, left only): zero values are accepted, one is
   * refused with the count named. */
  const double energy = 0.5;
  CHECK(gmi_steer_set_declared(a, NULL, 0) == GMI_OK, "%s", gmi_last_error());
  CHECK(gmi_steer_set_declared(a, &energy, 1) == GMI_ERROR_ARGUMENT, "a declared value accepted");
  CHECK(strstr(gmi_last_error(), "1 value(s) given") != NULL &&
            strstr(gmi_last_error(), "declares 0") != NULL,
        "message: %s", gmi_last_error());
  CHECK(gmi_steer_set_declared(a, &energy, -1) == GMI_ERROR_ARGUMENT, "count -1 accepted");
  gmi_steer_pose(a, rot_b, NULL, NULL, NULL);
  CHECK(memcmp(rot_a, rot_b, (size_t)joints * 4 * sizeof(double)) == 0, "pose changed");
  CHECK(fabs(gmi_steer_time(a) - 10) < 1e-9, "time changed: %g", gmi_steer_time(a));

  /* Reset: back at the start, time 0; the window's control clamped to the bounds. */
  CHECK(gmi_steer_reset(a, 10, -20, 30, GMI_STEER_AXES, 1e6, 0) == GMI_OK, "%s", gmi_last_error());
  CHECK(gmi_steer_time(a) == 0, "time after reset %g", gmi_steer_time(a));
  double c[2], upper[2];
  gmi_steer_window_control(a, c);
  gmi_model_bounds(walk, NULL, upper);
  CHECK(c[0] == upper[0], "control %g, upper bound %g", c[0], upper[0]);

  /* A sudden 90-degree turn at 60 fps: with the orientation warp (the default) the travel over
   * the last stride is within 10 degrees of it 2 s after the request (about 1.8 strides); with
   * GMI_STEER_NO_WARP, not yet (the windows turn at most 31.6 degrees per stride). Unknown option
   * bits are refused. */
  {
    gmi_steer* s[2] = {NULL, NULL};
    CHECK(gmi_steer_create(walk, 0, 0, 0, 0, GMI_STEER_HEADING_SPEED, 0, 100, &s[0]) == GMI_OK,
          "%s", gmi_last_error());
    CHECK(gmi_steer_create(walk, 0, 0, 0, GMI_STEER_NO_WARP, GMI_STEER_HEADING_SPEED, 0, 100,
                           &s[1]) == GMI_OK,
          "%s", gmi_last_error());
    if (!s[0] || !s[1]) return 1;
    double error[2];
    for (int k = 0; k < 2; ++k) {
      static double x[301], z[301];
      for (int f = 0; f <= 300; ++f) {
        if (f > 0)
          CHECK(gmi_steer_advance(s[k], 1.0 / 60, GMI_STEER_HEADING_SPEED, f <= 180 ? 0 : 90, 100,
                                  NULL, NULL) == GMI_OK,
                "%s", gmi_last_error());
        gmi_steer_pose(s[k], NULL, NULL, NULL, root);
        x[f] = root[0], z[f] = root[2];
      }
      const double h = atan2(x[300] - x[234], z[300] - z[234]) * 180 / 3.14159265358979323846;
      error[k] = fabs(h - 90);
      gmi_steer_free(s[k]);
    }
    printf("90-degree turn, 2 s after the request: %.1f degrees off with the warp, %.1f without\n",
           error[0], error[1]);
    CHECK(error[0] < 10, "with the warp, %g degrees off 2 s after the request", error[0]);
    CHECK(error[1] > 10, "without the warp, %g degrees off (it turned as fast)", error[1]);
    gmi_steer* bad = NULL;
    CHECK(gmi_steer_create(walk, 0, 0, 0, 16u, GMI_STEER_AXES, 0, 0, &bad) == GMI_ERROR_ARGUMENT,
          "option bit 16 accepted");
  }

  /* A model without gait windows. */
  gmi_steer* r = NULL;
  CHECK(gmi_steer_create(reach, 0, 0, 0, 0, GMI_STEER_AXES, 0, 0, &r) == GMI_ERROR_MODEL,
        "reaching model accepted");
  CHECK(r == NULL, "handle set on failure");
  CHECK(strstr(gmi_last_error(), "model 'reach' has no gait windows") != NULL, "message: %s",
        gmi_last_error());

  gmi_steer_free(a);
  gmi_steer_free(b);
  gmi_model_free(walk);
  gmi_model_free(reach);
  free(rot_a);
  free(rot_b);
  free(pos);
  printf("steer C ABI: %d windows in 10 s, walked %.1f cm, rho min %.3f, %d failure(s)\n", switches,
         walked, rho_min, failures);
  return failures ? 1 : 0;
}
