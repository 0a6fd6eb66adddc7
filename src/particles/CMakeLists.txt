# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(particles
  SOURCES integrate.cpp store.cpp system.cpp
  DEPENDS kinema::core)
