/* gmi's C ABI: load a built model, ask what it is, synthesize motions into your buffers.
 *
 * libgmi.so (pkg-config gmi; CMake find_package(gmi) then gmi::gmi_c), built on the runtime
 * alone (gmi::runtime: Eigen and the C++ standard library inside). C99 and C++; no C++ type and no
 * exception crosses it. docs/c-api.md is the guide, examples/synth.c a whole program.
 *
 * Conventions
 * - Handles are opaque: gmi_model (an immutable model, shareable between threads) and gmi_synth
 *   (a synthesizer: a workspace over one model, for one thread at a time). Free them with
 *   gmi_model_free / gmi_synth_free (a synth keeps its model alive: free them in any order).
 * - Functions that can fail return a gmi_status; GMI_OK is 0. On failure the message (one line,
 *   naming what was wrong) is gmi_last_error()'s, per thread, and every output is left as it was.
 * - Queries of a handle (counts, names) return 0, -1 or NULL for a null handle or an index out of
 *   range, and set the message too.
 * - Control vectors have gmi_model_dimension() entries, in the axes' units (gmi_model_axis_unit).
 * - Motions are frame-major: frame f, joint j is at [f * joints + j]. Quaternions are (x, y, z, w),
 *   unit length, the joint's local rotation (relative to its parent); translations are local
 *   (relative to the parent, in the skeleton's file units), positions global. Joint 0 is the root.
 */
#ifndef GMI_GMI_H
#define GMI_GMI_H

#include <stddef.h>

#if defined(__GNUC__)
#define GMI_API __attribute__((visibility("default")))
#else
#define GMI_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

typedef enum gmi_status {
  GMI_OK = 0,
  GMI_ERROR_ARGUMENT = 1,      /* a null pointer, a wrong size, an index out of range, not finite */
  GMI_ERROR_IO = 2,            /* a file that cannot be read or written */
  GMI_ERROR_MODEL = 3,         /* not a gmi model, damaged, or of another format version */
  GMI_ERROR_OUT_OF_BOUNDS = 4, /* a control further outside the samples' bounds than allowed */
  GMI_ERROR_BUFFER = 5,        /* a caller's buffer too small for the motion (ask the count first) */
  GMI_ERROR_MEMORY = 6,        /* out of memory */
  GMI_ERROR_INTERNAL = 7       /* anything else (a bug: please report the message) */
} gmi_status;

/* Flags of a synthesized motion (gmi_synthesize's *flags). */
#define GMI_FLAG_LENGTH_CLAMPED 1u /* its predicted length was outside 1/3..3 times the samples' */
#define GMI_FLAG_EXTRAPOLATED 2u   /* its control was outside the samples' bounds (within margin) */

typedef struct gmi_model gmi_model;
typedef struct gmi_synth gmi_synth;

/* The library's version, "MAJOR.MINOR.PATCH" (the SONAME carries MAJOR.MINOR). */
GMI_API const char* gmi_version(void);
/* The message of this thread's last failed call ("" when none failed). Valid until this thread's
 * next failing call. */
GMI_API const char* gmi_last_error(void);
/* A short name of a status ("GMI_ERROR_IO"). */
GMI_API const char* gmi_status_name(gmi_status status);

/* ---- models ---- */

/* Loads a model file written by `gmi build`. *out is set only on success. */
GMI_API gmi_status gmi_model_load(const char* path, gmi_model** out);
/* The same from the file's bytes in memory (copied: the buffer may be freed after the call). */
GMI_API gmi_status gmi_model_load_memory(const void* data, size_t size, gmi_model** out);
GMI_API void gmi_model_free(gmi_model* model);

GMI_API const char* gmi_model_name(const gmi_model* model);
/* The control space: D axes, their names and units ("" when the manifest gave none). */
GMI_API int gmi_model_dimension(const gmi_model* model);
GMI_API const char* gmi_model_axis_name(const gmi_model* model, int axis);
GMI_API const char* gmi_model_axis_unit(const gmi_model* model, int axis);
/* The samples' bounds per axis (D entries each; either may be NULL). */
GMI_API gmi_status gmi_model_bounds(const gmi_model* model, double* lower, double* upper);
/* The samples: N, their names, their control vectors (D entries). */
GMI_API int gmi_model_samples(const gmi_model* model);
GMI_API const char* gmi_model_sample_name(const gmi_model* model, int sample);
GMI_API gmi_status gmi_model_sample_control(const gmi_model* model, int sample, double* control);
/* Frames per second of synthesized motions, and the model's aligned frames (rho per frame and
 * weights are per aligned frame). */
GMI_API double gmi_model_frame_rate(const gmi_model* model);
GMI_API int gmi_model_aligned_frames(const gmi_model* model);
/* The skeleton: joints (parents precede children), names, parents (-1 for the root), rest
 * offsets from the parent (3 entries, file units), and the up axis ('y' or 'z'). */
GMI_API int gmi_model_joints(const gmi_model* model);
GMI_API const char* gmi_model_joint_name(const gmi_model* model, int joint);
GMI_API int gmi_model_joint_parent(const gmi_model* model, int joint);
GMI_API gmi_status gmi_model_joint_offset(const gmi_model* model, int joint, double* offset);
GMI_API char gmi_model_up_axis(const gmi_model* model);
/* The body root (the joint motion is measured at and below, e.g. the hips). */
GMI_API int gmi_model_body_root(const gmi_model* model);

/* ---- synthesis ---- */

/* A synthesizer over `model` with the defaults: start at the floor origin, heading 0, feet
 * locked (gait models), controls allowed 5% of an axis's range outside the bounds. */
GMI_API gmi_status gmi_synth_create(const gmi_model* model, gmi_synth** out);
GMI_API void gmi_synth_free(gmi_synth* synth);
/* Where the motion starts: the body root's floor position at frame 0 (x, z for Y-up skeletons;
 * x, y for Z-up) and the heading in degrees about the up axis (gait models: the travel direction
 * over the first stride, else the body root's heading at frame 0). As `gmi synth --start x,y
 * --heading deg`. */
GMI_API gmi_status gmi_synth_set_start(gmi_synth* synth, double floor_x, double floor_y,
                                       double heading_degrees);
/* Foot locking of gait models (1, the default) or the raw blend (0). */
GMI_API gmi_status gmi_synth_set_foot_lock(gmi_synth* synth, int on);
/* How far outside the samples' bounds a control may be, as a fraction of each axis's range
 * (default 0.05, as `gmi synth --margin`; any value up to 1e15 as --allow-extrapolation). */
GMI_API gmi_status gmi_synth_set_margin(gmi_synth* synth, double margin);

/* The number of frames gmi_synthesize writes for `control`. */
GMI_API gmi_status gmi_synth_frame_count(gmi_synth* synth, const double* control, int* frames);
/* Synthesizes the motion for `control` (what `gmi synth --at` writes) into buffers of `capacity`
 * frames: rotations (capacity * joints * 4, quaternions x, y, z, w; required), translations
 * (capacity * joints * 3, every joint's local translation: joint 0's is the root's translation;
 * may be NULL) and positions (capacity * joints * 3, global joint positions; may be NULL).
 * *frames receives the motion's frame count, *flags (may be NULL) GMI_FLAG_*. GMI_ERROR_BUFFER
 * when capacity is smaller than the motion (ask gmi_synth_frame_count first). */
GMI_API gmi_status gmi_synthesize(gmi_synth* synth, const double* control, int capacity,
                                  double* rotations, double* translations, double* positions,
                                  int* frames, unsigned* flags);
/* The reliability rho in [0, 1] of the motion for `control` (1 at a sample; docs/method.md),
 * and per aligned frame (gmi_model_aligned_frames entries; may be NULL). */
GMI_API gmi_status gmi_synth_rho(gmi_synth* synth, const double* control, double* rho,
                                 double* rho_per_frame);
/* The expected error of the motion for `control` and its 80% interval (docs/method.md "Expected
 * error"), as `gmi synth` prints it: pose[3] = expected, lower, upper of the mean body-joint
 * position error (file units); control[3] (may be NULL) the same for the control (an end
 * effector's 3D distance, file units, else ||c - c_hat|| in the axes' units), NaN when the model
 * has no extractor: the part the extractor sees is measured on the motion for `control`, which
 * this call synthesizes (an end effector's reach, which it does not see, is expected; every other
 * extractor sees the whole control, and the three values are its measured error). All NaN for a
 * model without kriging (rbf, blend-space, trend). The first call calibrates on the model's
 * samples (milliseconds), later calls reuse it. */
GMI_API gmi_status gmi_synth_expected_error(gmi_synth* synth, const double* control, double* pose,
                                            double* control_error);
/* The kernel weights of the N samples at aligned frame `frame` for `control` (they sum to 1). */
GMI_API gmi_status gmi_synth_weights(gmi_synth* synth, const double* control, int frame,
                                     double* weights);

/* ---- steering (live control of a gait model, docs/steer.md) ---- */

/* A steering controller: a character walking a gait model (one built with gait windows, e.g. the
 * walk model of `gmi demo --walk`) under a control that may change every frame. One per character
 * and thread; gmi_steer_advance allocates nothing. */
typedef struct gmi_steer gmi_steer;

/* What a control's two numbers (a, b) mean. */
typedef enum gmi_steer_kind {
  GMI_STEER_AXES = 0,          /* the model's axes: the two-stride displacement (forward, left) */
  GMI_STEER_HEADING_SPEED = 1, /* a: heading in degrees about the up axis (world), b: speed in
                                  file units per second */
  GMI_STEER_TARGET = 2         /* a floor point to walk to (x, z for Y-up skeletons; x, y Z-up) */
} gmi_steer_kind;

/* Options of gmi_steer_create (or-ed). */
#define GMI_STEER_RESYNTHESIZE 1u /* a new control at once (the incoming window re-synthesized,
                                     phase held), not at the next stride boundary (default) */
#define GMI_STEER_NO_FOOT_LOCK 2u /* the raw blend: planted feet not held */
#define GMI_STEER_EXTRAPOLATE 4u  /* controls out to 25% of an axis's range beyond the samples'
                                     bounds, instead of clamped to them */
#define GMI_STEER_NO_WARP 8u      /* no orientation warp: a heading or target turned toward by the
                                     windows alone (docs/steer.md, "Turning faster") */

/* Flags of a frame (gmi_steer_advance's *flags). */
#define GMI_STEER_FLAG_CLAMPED 1u       /* the newest window's control was cut back to the bounds */
#define GMI_STEER_FLAG_EXTRAPOLATED 2u  /* ... or lies outside them (GMI_STEER_EXTRAPOLATE) */
#define GMI_STEER_FLAG_SWITCHED 4u      /* a window was synthesized during this call */
#define GMI_STEER_FLAG_BLENDING 8u      /* two windows are blended (their shared stride) */
#define GMI_STEER_FLAG_LEFT_CONTACT 16u /* the left foot is planted (held) */
#define GMI_STEER_FLAG_RIGHT_CONTACT 32u

/* A controller over `model` starting at the floor point (start_x, start_y) facing heading_degrees,
 * under the control (kind, a, b) for its first window; GMI_ERROR_MODEL for a model without gait
 * windows (the message names it). */
GMI_API gmi_status gmi_steer_create(const gmi_model* model, double start_x, double start_y,
                                    double heading_degrees, unsigned options, int kind, double a,
                                    double b, gmi_steer** out);
GMI_API void gmi_steer_free(gmi_steer* steer);
/* Starts over at a floor point and heading with a control. */
GMI_API gmi_status gmi_steer_reset(gmi_steer* steer, double start_x, double start_y,
                                   double heading_degrees, int kind, double a, double b);
/* Advances by dt seconds (0..10) under the control (kind, a, b). *rho (may be NULL) receives the
 * reliability of the blended windows, *flags (may be NULL) GMI_STEER_FLAG_*. A control or dt that
 * is not finite is GMI_ERROR_ARGUMENT and changes nothing. */
GMI_API gmi_status gmi_steer_advance(gmi_steer* steer, double dt, int kind, double a, double b,
                                     double* rho, unsigned* flags);
/* The current pose: rotations (joints * 4, local quaternions x, y, z, w; may be NULL),
 * translations (joints * 3, local; may be NULL), positions (joints * 3, global; may be NULL) and
 * root (7: the body root's global position x, y, z and rotation x, y, z, w; may be NULL). */
GMI_API gmi_status gmi_steer_pose(gmi_steer* steer, double* rotations, double* translations,
                                  double* positions, double* root);
/* Seconds since the start, and the newest window's control (2 entries, the axes' units). */
GMI_API double gmi_steer_time(const gmi_steer* steer);
GMI_API gmi_status gmi_steer_window_control(const gmi_steer* steer, double* control);
/* The declared axes' values (the model's axes after its two displacement axes, such as a style's
 * energy: `count` of them, in the model's axis order; gmi_model_dimension - 2) for every window
 * synthesized from now on (the samples' mean until then). Clamped to the samples' bounds
 * (GMI_STEER_FLAG_CLAMPED) unless GMI_STEER_EXTRAPOLATE. A value that is not finite or a count
 * other than the model's declared axes is GMI_ERROR_ARGUMENT (the message names the axis) and
 * changes nothing. No allocation. */
GMI_API gmi_status gmi_steer_set_declared(gmi_steer* steer, const double* values, int count);

/* Writes a motion of `frames` frames (buffers as gmi_synthesize's; translations NULL: every joint
 * at its rest offset) as BVH with the model's skeleton and channel layout, atomically. */
GMI_API gmi_status gmi_write_bvh(const gmi_model* model, const char* path, int frames,
                                 const double* rotations, const double* translations);

#ifdef __cplusplus
}
#endif

#endif /* GMI_GMI_H */
