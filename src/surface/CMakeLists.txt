# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(surface
  SOURCES marching_cubes.cpp particle_surface.cpp mesh_io.cpp
  DEPENDS kinema::sph)
