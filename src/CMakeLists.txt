# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
add_subdirectory(core)
add_subdirectory(curve)
add_subdirectory(anim)
add_subdirectory(skeleton)
add_subdirectory(mocap)
add_subdirectory(morph)
add_subdirectory(particles)
add_subdirectory(sph)
add_subdirectory(surface)
