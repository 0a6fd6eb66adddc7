// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMarchingCubes.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSMPTools.h>

#include "surface_peers.h"

namespace kinema::bench {

struct VtkSurface::State {
  vtkNew<vtkImageData> image;
  vtkNew<vtkFlyingEdges3D> flying;
  vtkNew<vtkMarchingCubes> marching;
  bool use_flying = true;
};

VtkSurface::VtkSurface(const std::vector<float>& values, int n, float h, bool flying, int threads) : state(new State) {
  vtkSMPTools::SetBackend("STDThread");
  vtkSMPTools::Initialize(threads);
  state->use_flying = flying;
  state->image->SetDimensions(n, n, n);
  state->image->SetSpacing(h, h, h);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) scalars->SetValue(static_cast<vtkIdType>(i), values[i]);
  state->image->GetPointData()->SetScalars(scalars);
  state->flying->SetInputData(state->image);
  state->flying->SetValue(0, 0.0);
  state->flying->ComputeNormalsOn();
  state->flying->ComputeGradientsOff();
  state->flying->ComputeScalarsOff();
  state->marching->SetInputData(state->image);
  state->marching->SetValue(0, 0.0);
  state->marching->ComputeNormalsOn();
  state->marching->ComputeGradientsOff();
  state->marching->ComputeScalarsOff();
}

VtkSurface::~VtkSurface() { delete state; }

PeerMesh VtkSurface::run() {
  vtkPolyData* out = nullptr;
  if (state->use_flying) {
    state->flying->Modified();
    state->flying->Update();
    out = state->flying->GetOutput();
  } else {
    state->marching->Modified();
    state->marching->Update();
    out = state->marching->GetOutput();
  }
  return {static_cast<std::size_t>(out->GetNumberOfPoints()), static_cast<std::size_t>(out->GetNumberOfPolys())};
}

}  // namespace kinema::bench
