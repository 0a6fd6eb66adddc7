# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(sph
  SOURCES fluid.cpp kernels.cpp scene.cpp search_common.cpp hashed_grid.cpp kd_tree.cpp octree.cpp
  DEPENDS kinema::particles)
