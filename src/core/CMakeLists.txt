# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(core SOURCES assert.cpp file.cpp ply_mesh.cpp portable_math.cpp task.cpp triangle_mesh.cpp DEPENDS kinema_third_party)
