#!/usr/bin/env python3
"""VTK's CPU ray caster (vtkFixedPointVolumeRayCastMapper, Debian's python3-vtk9) on one view, for
render_bench's side-by-side figure. Run under a display (xvfb-run): VTK opens an OpenGL window to
show the CPU image, as our window will.

usage: vtk_render.py JOB.json    (raw, dims, spacing, opacity [[v, a]], color [[v, r, g, b]],
                                  eye, target, up, fov, size, step, runs; optional shade with
                                  light [x, y, z] (the way it travels), ambient, diffuse,
                                  specular, shininess)
prints: vtk_seconds MEDIAN_SECONDS_PER_FRAME threads N
"""
import json, statistics, sys, time

import numpy as np
import vtk
from vtk.util import numpy_support


def main():
    with open(sys.argv[1]) as f:
        job = json.load(f)
    values = np.fromfile(job["raw"], np.uint8)
    image = vtk.vtkImageData()
    image.SetDimensions(*job["dims"])
    image.SetSpacing(*job["spacing"])
    image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(values, deep=True, array_type=vtk.VTK_UNSIGNED_CHAR))

    mapper = vtk.vtkFixedPointVolumeRayCastMapper()
    mapper.SetInputData(image)
    mapper.SetAutoAdjustSampleDistances(0)
    mapper.SetSampleDistance(job["step"])  # world units, as ours
    mapper.SetImageSampleDistance(1.0)     # one ray per pixel
    opacity = vtk.vtkPiecewiseFunction()
    for v, a in job["opacity"]:
        opacity.AddPoint(v, a)
    color = vtk.vtkColorTransferFunction()
    for v, r, g, b in job["color"]:
        color.AddRGBPoint(v, r, g, b)
    prop = vtk.vtkVolumeProperty()
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(min(job["spacing"]))  # opacity per voxel, as ours
    prop.SetColor(color)
    prop.SetInterpolationTypeToLinear()
    if job.get("shade"):  # ours: Blinn-Phong from central differences, one directional light
        prop.ShadeOn()
        prop.SetAmbient(job["ambient"])
        prop.SetDiffuse(job["diffuse"])
        prop.SetSpecular(job["specular"])
        prop.SetSpecularPower(job["shininess"])
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    renderer = vtk.vtkRenderer()
    renderer.AddVolume(volume)
    if job.get("shade"):
        light = vtk.vtkLight()
        light.SetLightTypeToSceneLight()
        light.SetPositional(False)
        light.SetFocalPoint(*job["target"])
        light.SetPosition(*[t - d for t, d in zip(job["target"], job["light"])])
        renderer.RemoveAllLights()
        renderer.AddLight(light)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.AddRenderer(renderer)
    window.SetSize(job["size"], job["size"])
    camera = renderer.GetActiveCamera()
    camera.SetPosition(*job["eye"])
    camera.SetFocalPoint(*job["target"])
    camera.SetViewUp(*job["up"])
    camera.SetViewAngle(job["fov"])
    renderer.ResetCameraClippingRange()
    window.Render()  # the first frame builds VTK's tables
    times = []
    for i in range(job["runs"]):
        camera.Azimuth(1e-3 if i % 2 else -1e-3)  # a changed view: VTK casts every ray again
        start = time.perf_counter()
        window.Render()
        times.append(time.perf_counter() - start)
    print(f"vtk_seconds {statistics.median(times):.6f} threads {mapper.GetNumberOfThreads()}")


if __name__ == "__main__":
    main()
