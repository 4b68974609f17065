"""gmi from Python: geostatistical motion interpolation with numpy arrays in and out.

    import gmi
    model = gmi.Model.load("reach.gmi")            # or gmi.build("fam/reach.toml")
    motion = model.synthesize([120, 90])           # gmi synth reach.gmi --at 120,90
    motion.positions                               # (F, J, 3) float64, global joint positions
    motion.rotations                               # (F, J, 4) local quaternions (x, y, z, w)
    motion.rho, motion.rho_per_frame               # reliability: float, (T,)
    motion.save("reach-120-90.bvh")                # the bytes gmi synth writes
    batch = model.synthesize_many(C)               # C: (S, D); C++ threads, GIL released
    model.weights([120, 90], frame=40)             # (N,) kernel weights
    model.reliability(C)                           # (S,)

Shapes: N samples, D control axes, T aligned frames, F frames of a motion, J joints, S control
vectors. Errors are gmi.Error with gmi's one-line messages. gmi.dask runs synthesize_many over a
Dask cluster. docs/python.md is the guide.
"""

from ._gmi import Batch, Error, Model, ModelFault, Motion, Skeleton, build, read_bvh

__all__ = ["Batch", "Error", "Model", "ModelFault", "Motion", "Skeleton", "build", "read_bvh"]
