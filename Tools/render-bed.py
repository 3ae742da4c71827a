#!/usr/bin/python3
"""Renders the bed of a moving-wall run at three moments of the wall's stroke (its start, middle and
end) from the run's own VTK output, as one PNG with three labelled side views.

    /usr/bin/python3 Tools/render-bed.py output/main-job -o Documentation/figures/bed-stroke.png

RUN_DIR is a run's output folder (Documentation/Output.md): it must hold <name>.pvd with its
<name>_particles_<k>.vtu frames, <name>.csv (for the wall position W and the stroke's start, the
first row where W grows) and <name>.resolved.ini (for the box depth). The spheres are drawn at their
radius and coloured by speed; the box is drawn as an outline of its walls at the frame's W, the
moving wall x = W shaded. The view looks along +y, so x (the stroke) runs to the right and z up.

Uses VTK's Python bindings (Debian: python3-vtk9) with offscreen rendering. Without a display
($DISPLAY unset) the script runs itself again under xvfb-run (Debian: xvfb), unless --no-xvfb.
"""

import argparse
import configparser
import os
import shutil
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", type=Path, help="a moving-wall run's output folder, e.g. output/main-job")
    parser.add_argument("-o", "--output", type=Path, default=None,
                        help="the PNG to write (default: RUN_DIR/<name>_stroke.png)")
    parser.add_argument("--name", default=None, help="the run's name (default: the only *.pvd in RUN_DIR)")
    parser.add_argument("--panel-size", type=int, nargs=2, default=[420, 900], metavar=("W", "H"),
                        help="pixels of each of the three panels (default 420 900)")
    parser.add_argument("--no-xvfb", action="store_true", help="never re-run under xvfb-run")
    return parser.parse_args(argv)


def find_name(run_dir, name):
    if name:
        return name
    collections = sorted(run_dir.glob("*.pvd"))
    if len(collections) != 1:
        sys.exit(f"error: {run_dir} holds {len(collections)} .pvd files; say which run with --name")
    return collections[0].stem


def read_frames(pvd):
    """[(time, particles file)] of a .pvd collection, in time order."""
    root = ElementTree.parse(pvd).getroot()
    frames = [(float(d.get("timestep")), pvd.parent / d.get("file"))
              for d in root.iter("DataSet") if d.get("part") == "0"]
    return sorted(frames)


def read_wall_position(csv):
    """(times, W) from the run's CSV time series."""
    import numpy

    data = numpy.genfromtxt(csv, delimiter=",", names=True, comments="#")
    if "W" not in data.dtype.names:
        sys.exit(f"error: {csv} has no column W: not a moving-wall run")
    return data["time"], data["W"]


def choose_frames(frames, times, widths):
    """The frames nearest the start, middle and end of the stroke, with W at each frame's time."""
    import numpy

    growing = numpy.nonzero(numpy.diff(widths) > 0)[0]
    if len(growing) == 0:
        sys.exit("error: W never grows in the CSV: the wall did not move")
    start, end = times[growing[0]], times[-1]
    frame_times = numpy.array([t for t, _ in frames])
    chosen = []
    for target in (start, 0.5 * (start + end), end):
        k = int(numpy.argmin(numpy.abs(frame_times - target)))
        time, path = frames[k]
        chosen.append((time, path, float(numpy.interp(time, times, widths))))
    return chosen


def render(run_dir, name, output, panel_size):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    frames = read_frames(run_dir / f"{name}.pvd")
    times, widths = read_wall_position(run_dir / f"{name}.csv")
    config = configparser.ConfigParser(inline_comment_prefixes=(";",))
    config.read(run_dir / f"{name}.resolved.ini")
    depth = config.getfloat("box", "depth", fallback=0.025)
    chosen = choose_frames(frames, times, widths)

    grids = []
    for _, path, _ in chosen:
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(str(path))
        reader.Update()
        grid = reader.GetOutput()
        velocity = vtk_to_numpy(grid.GetPointData().GetArray("velocity"))
        speed = vtk.vtkDoubleArray()
        speed.SetName("speed")
        for v in velocity:
            speed.InsertNextValue(float((v ** 2).sum() ** 0.5))
        grid.GetPointData().AddArray(speed)
        grids.append(grid)
    # One colour scale for all panels: up to the wall's speed scale (the fastest grains at the end).
    top_speed = max(g.GetPointData().GetArray("speed").GetRange()[1] for g in grids)
    top_speed = max(top_speed, 1e-6)
    heights = [vtk_to_numpy(g.GetPoints().GetData())[:, 2].max() for g in grids]
    view_height = 1.08 * max(max(heights), 0.1)
    view_width = 1.05 * max(w for _, _, w in chosen)

    lookup = vtk.vtkLookupTable()
    lookup.SetHueRange(0.667, 0.0)
    lookup.SetTableRange(0.0, top_speed)
    lookup.Build()

    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(3 * panel_size[0], panel_size[1])
    window.SetMultiSamples(0)
    for panel, ((time, _, width), grid) in enumerate(zip(chosen, grids)):
        renderer = vtk.vtkRenderer()
        renderer.SetViewport(panel / 3.0, 0.0, (panel + 1) / 3.0, 1.0)
        renderer.SetBackground(1.0, 1.0, 1.0)
        window.AddRenderer(renderer)

        sphere = vtk.vtkSphereSource()
        sphere.SetRadius(1.0)
        sphere.SetThetaResolution(14)
        sphere.SetPhiResolution(10)
        grid.GetPointData().SetActiveScalars("radius")
        glyphs = vtk.vtkGlyph3D()
        glyphs.SetInputData(grid)
        glyphs.SetSourceConnection(sphere.GetOutputPort())
        glyphs.SetScaleModeToScaleByScalar()
        glyphs.SetScaleFactor(1.0)
        glyphs.SetColorModeToColorByScalar()
        glyphs.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, "radius")
        glyphs.SetInputArrayToProcess(3, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, "speed")
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputConnection(glyphs.GetOutputPort())
        mapper.SetLookupTable(lookup)
        mapper.SetScalarRange(0.0, top_speed)
        mapper.SetScalarModeToUsePointFieldData()
        mapper.SelectColorArray("speed")
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        renderer.AddActor(actor)

        # The walls as the outline of the box [0, W] x [0, depth] x [0, view height].
        outline = vtk.vtkOutlineSource()
        outline.SetBounds(0.0, width, 0.0, depth, 0.0, view_height)
        outline_mapper = vtk.vtkPolyDataMapper()
        outline_mapper.SetInputConnection(outline.GetOutputPort())
        outline_actor = vtk.vtkActor()
        outline_actor.SetMapper(outline_mapper)
        outline_actor.GetProperty().SetColor(0.1, 0.1, 0.1)
        outline_actor.GetProperty().SetLineWidth(2.0)
        renderer.AddActor(outline_actor)
        # The moving wall x = W, shaded and in front of the grains' side of the view.
        wall = vtk.vtkPlaneSource()
        wall.SetOrigin(width, -0.002, 0.0)
        wall.SetPoint1(width, -0.002, view_height)
        wall.SetPoint2(width + 0.002, -0.002, 0.0)
        wall_mapper = vtk.vtkPolyDataMapper()
        wall_mapper.SetInputConnection(wall.GetOutputPort())
        wall_actor = vtk.vtkActor()
        wall_actor.SetMapper(wall_mapper)
        wall_actor.GetProperty().SetColor(0.85, 0.1, 0.1)
        renderer.AddActor(wall_actor)

        label = vtk.vtkTextActor()
        label.SetInput(f"t = {time:.2f} s\nW = {width * 1000:.0f} mm")
        label.GetTextProperty().SetFontSize(max(14, panel_size[0] // 16))
        label.GetTextProperty().SetColor(0.0, 0.0, 0.0)
        label.GetTextProperty().SetJustificationToRight()
        label.GetTextProperty().SetVerticalJustificationToTop()
        label.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
        label.SetPosition(0.97, 0.97)
        renderer.AddActor2D(label)
        if panel == 2:
            bar = vtk.vtkScalarBarActor()
            bar.SetLookupTable(lookup)
            bar.SetTitle("speed [m/s]")
            bar.SetNumberOfLabels(4)
            bar.SetLabelFormat("%.2f")
            bar.GetTitleTextProperty().SetColor(0.0, 0.0, 0.0)
            bar.GetLabelTextProperty().SetColor(0.0, 0.0, 0.0)
            bar.GetTitleTextProperty().SetFontSize(14)
            bar.GetLabelTextProperty().SetFontSize(12)
            bar.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
            bar.SetPosition(0.6, 0.35)
            bar.SetWidth(0.3)
            bar.SetHeight(0.35)
            renderer.AddActor2D(bar)

        camera = renderer.GetActiveCamera()
        camera.ParallelProjectionOn()
        # Same scale in every panel; the box at the left, label and colour bar to its right.
        aspect = panel_size[0] / panel_size[1]
        scale = 0.52 * max(view_height, 2.2 * view_width / aspect)
        focal_x = scale * aspect - 0.04 * scale
        camera.SetFocalPoint(focal_x, 0.5 * depth, 0.5 * view_height)
        camera.SetPosition(focal_x, -1.0, 0.5 * view_height)
        camera.SetViewUp(0.0, 0.0, 1.0)
        camera.SetParallelScale(scale)
        renderer.ResetCameraClippingRange()

    window.Render()
    capture = vtk.vtkWindowToImageFilter()
    capture.SetInput(window)
    capture.ReadFrontBufferOff()
    capture.Update()
    writer = vtk.vtkPNGWriter()
    output.parent.mkdir(parents=True, exist_ok=True)
    writer.SetFileName(str(output))
    writer.SetInputConnection(capture.GetOutputPort())
    writer.Write()
    for time, path, width in chosen:
        print(f"render-bed: t = {time:.3f} s, W = {width:.4f} m: {path.name}")
    print(f"render-bed: wrote {output}")


def main(argv):
    arguments = parse_arguments(argv)
    if not os.environ.get("DISPLAY") and not arguments.no_xvfb and not os.environ.get("RENDER_BED_UNDER_XVFB"):
        xvfb = shutil.which("xvfb-run")
        if xvfb:
            os.environ["RENDER_BED_UNDER_XVFB"] = "1"
            os.execv(xvfb, [xvfb, "-a", "-s", "-screen 0 1920x1080x24", sys.executable, __file__, *argv])
    run_dir = arguments.run_dir
    if not run_dir.is_dir():
        sys.exit(f"error: {run_dir} is not a folder (run bash Tools/run-main-job.sh first)")
    name = find_name(run_dir, arguments.name)
    output = arguments.output or run_dir / f"{name}_stroke.png"
    render(run_dir, name, output, arguments.panel_size)


if __name__ == "__main__":
    main(sys.argv[1:])
