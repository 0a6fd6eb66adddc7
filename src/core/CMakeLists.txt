# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: Kinema contributors
kinema_add_module(core SOURCES assert.cpp task.cpp DEPENDS kinema_third_party)
