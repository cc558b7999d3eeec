"""The mathematics of TransformLab: numpy only, never Qt.

Conventions (those of GLM, which the lecture names): column vectors P' = M·P, right-handed
coordinates, angles in radians, float64 arrays. Every function returns a new array, never a
view of its input. Bad input raises :class:`transforms.errors.TransformError` (a ``ValueError``)
whose message a student can read.

Modules: ``matrices2d`` (3x3), ``matrices3d`` (4x4, projections), ``homogeneous`` (points,
vectors, normals), ``analysis`` (determinant, inverse, classification, decomposition),
``quaternion``, ``euler``, ``arcball``, ``opcount``, ``errors``.
"""
