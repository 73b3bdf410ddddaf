# Type stubs for the `sightline` extension module (python/src/). Keep in step with plan_keywords():
# python/tests/test_sightline.py checks that plan()'s keywords here are exactly the CLI's flags.
from os import PathLike
from typing import Any, Callable, Literal, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

StrPath = Union[str, PathLike[str]]
Vec3Like = Union[Sequence[float], npt.ArrayLike]

class ParameterError(ValueError):
    keyword: str

class MeshError(OSError):
    filename: str

class GeometryError(ValueError):
    triangle: Optional[int]

class Mesh:
    @staticmethod
    def from_arrays(vertices: npt.ArrayLike, triangles: npt.ArrayLike,
                    max_triangles: int = ...) -> Mesh: ...
    @property
    def vertices(self) -> npt.NDArray[np.float64]: ...
    @property
    def triangles(self) -> npt.NDArray[np.uint32]: ...
    @property
    def normals(self) -> npt.NDArray[np.float64]: ...
    @property
    def areas(self) -> npt.NDArray[np.float64]: ...
    @property
    def object_ids(self) -> npt.NDArray[np.uint32]: ...
    @property
    def object_names(self) -> list[str]: ...
    @property
    def area(self) -> float: ...
    @property
    def bbox(self) -> npt.NDArray[np.float64]: ...
    @property
    def closed(self) -> bool: ...
    @property
    def source(self) -> Optional[str]: ...
    @property
    def scale(self) -> float: ...
    @property
    def up(self) -> str: ...
    @property
    def to_plan_frame(self) -> list[tuple[float, float, float]]: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def degenerate_dropped(self) -> int: ...
    @property
    def vertices_welded(self) -> int: ...
    def __len__(self) -> int: ...

def load_mesh(path: StrPath, *, scale: Optional[float] = None, units: Optional[str] = None,
              up: Optional[str] = None, max_triangles: Optional[int] = None) -> Mesh: ...

class Progress:
    guards: int
    covered_area: float
    reachable_area: float
    elapsed_s: float
    @property
    def coverage(self) -> float: ...

Status = Literal["complete", "partial", "time_limit", "max_guards", "stopped", "no_free_space"]

class Plan:
    @property
    def status(self) -> Status: ...
    @property
    def guards(self) -> npt.NDArray[np.float64]: ...
    @property
    def yaw(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def pitch(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def guard_new_area(self) -> npt.NDArray[np.float64]: ...
    @property
    def unreachable_guards(self) -> npt.NDArray[np.float64]: ...
    @property
    def tour(self) -> npt.NDArray[np.int64]: ...
    @property
    def path(self) -> npt.NDArray[np.float64]: ...
    @property
    def path_guard(self) -> npt.NDArray[np.int64]: ...
    @property
    def path_length(self) -> float: ...
    @property
    def closed(self) -> bool: ...
    @property
    def coverage(self) -> float: ...
    @property
    def coverage_of_reachable(self) -> float: ...
    @property
    def patch_seen(self) -> npt.NDArray[np.bool_]: ...
    @property
    def patch_views(self) -> npt.NDArray[np.uint32]: ...
    @property
    def single_view_coverage(self) -> float: ...
    @property
    def views_histogram(self) -> Optional[list[float]]: ...
    @property
    def patch_unreachable(self) -> npt.NDArray[np.bool_]: ...
    @property
    def patch_area(self) -> npt.NDArray[np.float64]: ...
    @property
    def patch_centre(self) -> npt.NDArray[np.float64]: ...
    @property
    def patch_triangle(self) -> npt.NDArray[np.uint32]: ...
    @property
    def triangle_patch(self) -> npt.NDArray[np.int64]: ...
    @property
    def patch_size(self) -> float: ...
    @property
    def workspace(self) -> npt.NDArray[np.float64]: ...
    @property
    def timings(self) -> dict[str, float]: ...
    @property
    def free_space(self) -> dict[str, Any]: ...
    @property
    def guard_bound(self) -> dict[str, Any]:
        """plan.json's guard_bound. `lower` holds for any viewpoints in the workspace (the larger
        of `witness` and `fractional_witness["bound"]`) and `gap` = guards / lower. `pool_lp`
        bounds only covers drawn from the plan's own candidate pool: never a gap."""
        ...
    @property
    def export(
    plan: Union[Plan, StrPath],
    outdir: StrPath,
    *,
    origin: Sequence[float],
    format: Optional[str] = None,
    speed: Optional[float] = None,
    takeoff_alt: Optional[float] = None,
    hold: Optional[float] = None,
    heading_mode: Optional[str] = None,
    end: Optional[str] = None,
    firmware: Optional[str] = None,
    gimbal_pitch: Optional[Sequence[float]] = None,
    footprint: Optional[bool] = None,
    allow_below_origin: Optional[bool] = None,
    max_flight_time: Optional[float] = None,
    reserve: Optional[float] = None,
    max_waypoints: Optional[int] = None,
    home: Optional[Sequence[float]] = None,
) -> dict[str, Any]:
    """Mission files like `sightline export` (docs/missions.md); a Plan is written to
    outdir/plan.json first. Returns files, waypoints, photos, split, sorties,
    total_flight_time_s, longest_flight_time_s."""
    ...

def audit(self) -> Optional[dict[str, Any]]: ...
    @property
    def tour_stats(self) -> dict[str, float]: ...
    @property
    def guard_stats(self) -> dict[str, Any]: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def mesh(self) -> Mesh: ...
    def to_json(self) -> str: ...
    def write(self, outdir: StrPath, render: Optional[bool] = None) -> None: ...

class FloorPlan:
    @property
    def status(self) -> Status: ...
    @property
    def mode(self) -> Literal["interior", "exterior"]: ...
    @property
    def guards(self) -> npt.NDArray[np.float64]: ...
    @property
    def heading(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def unreachable_guards(self) -> npt.NDArray[np.float64]: ...
    @property
    def tour(self) -> npt.NDArray[np.int64]: ...
    @property
    def path(self) -> npt.NDArray[np.float64]: ...
    @property
    def path_guard(self) -> npt.NDArray[np.int64]: ...
    @property
    def path_length(self) -> float: ...
    @property
    def closed(self) -> bool: ...
    @property
    def coverage(self) -> float: ...
    @property
    def coverage_of_reachable(self) -> float: ...
    @property
    def timings(self) -> dict[str, float]: ...
    def to_json(self) -> str: ...
    def write(self, outdir: StrPath, render: Optional[bool] = None) -> None: ...

def plan(
    mesh: Union[Mesh, StrPath],
    *,
    progress: Optional[Callable[[Progress], Optional[bool]]] = None,
    config: Optional[StrPath] = None,
    max_range: Optional[float] = None,
    min_range: Optional[float] = None,
    max_incidence: Optional[float] = None,
    two_sided: bool = False,
    patch_size: Optional[float] = None,
    fov: Optional[Sequence[float]] = None,
    camera: Optional[StrPath] = None,
    gsd: Optional[float] = None,
    pitch_range: Optional[Sequence[float]] = None,
    yaw: Optional[str] = None,
    scale: Optional[float] = None,
    units: Optional[str] = None,
    up: Optional[str] = None,
    max_triangles: Optional[int] = None,
    coverage: Optional[float] = None,
    candidates: Optional[int] = None,
    workspace: Optional[Sequence[float]] = None,
    margin: Optional[float] = None,
    clearance: Optional[float] = None,
    min_altitude: Optional[float] = None,
    voxel_size: Optional[float] = None,
    free_space_memory: Optional[float] = None,
    max_voxels: Optional[int] = None,
    enter_enclosed: bool = False,
    quiet: bool = False,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
    max_guards: Optional[int] = None,
    time_limit: Optional[float] = None,
    guards: Optional[Literal["randomized", "greedy"]] = None,
    sampling: Optional[Literal["rays", "rejection"]] = None,
    scoring: Optional[Literal["estimate", "exact"]] = None,
    pool: Optional[int] = None,
    no_prune: bool = False,
    resolve: bool = False,
    resolve_per_round: Optional[int] = None,
    resolve_pool: Optional[int] = None,
    no_merge: bool = False,
    no_guard_bound: bool = False,
    guard_bound_time: Optional[float] = None,
    audit_points: Optional[int] = None,
    views_per_point: Optional[int] = None,
    triangulation_angle: Optional[Sequence[float]] = None,
    start: Optional[Vec3Like] = None,
    closed: bool = False,
    exterior: bool = False,
    no_render: bool = False,
    views: Union[str, Sequence[str], None] = None,
    size: Union[str, Sequence[int], None] = None,
    colour_by: Optional[Literal["coverage", "count"]] = None,
    report_viewer: Optional[Literal["on", "off"]] = None,
) -> Union[Plan, FloorPlan]: ...

def plan_keywords() -> list[str]: ...

class Visibility:
    @property
    def seen_area(self) -> float: ...
    @property
    def total_area(self) -> float: ...
    @property
    def fraction(self) -> float: ...
    @property
    def rays(self) -> int: ...
    @property
    def patch_size(self) -> float: ...
    @property
    def patch_seen(self) -> npt.NDArray[np.bool_]: ...
    @property
    def patch_area(self) -> npt.NDArray[np.float64]: ...
    @property
    def patch_triangle(self) -> npt.NDArray[np.uint32]: ...
    @property
    def yaw(self) -> Optional[float]: ...
    @property
    def pitch(self) -> Optional[float]: ...

def visibility(
    mesh: Union[Mesh, StrPath],
    point: Vec3Like,
    *,
    max_range: Optional[float] = None,
    min_range: Optional[float] = None,
    max_incidence: Optional[float] = None,
    two_sided: bool = False,
    patch_size: Optional[float] = None,
    fov: Optional[Sequence[float]] = None,
    camera: Optional[StrPath] = None,
    gsd: Optional[float] = None,
    look_at: Optional[Vec3Like] = None,
    yaw: Optional[float] = None,
    pitch: Optional[float] = None,
    scale: Optional[float] = None,
    units: Optional[str] = None,
    up: Optional[str] = None,
    max_triangles: Optional[int] = None,
) -> Visibility: ...

class Audit:
    @property
    def coverage(self) -> float: ...
    @property
    def standard_error(self) -> float: ...
    @property
    def coverable(self) -> float: ...
    @property
    def coverable_standard_error(self) -> float: ...
    @property
    def coverable_estimated(self) -> bool: ...
    @property
    def samples(self) -> int: ...
    @property
    def viewpoints(self) -> int: ...
    @property
    def viewpoints_inside_solid(self) -> int: ...
    @property
    def rays(self) -> int: ...
    @property
    def covered_area(self) -> float: ...
    @property
    def sample_points(self) -> npt.NDArray[np.float64]: ...
    @property
    def sample_state(self) -> npt.NDArray[np.uint8]: ...
    @property
    def objects(self) -> list[dict[str, Any]]: ...
    @property
    def gaps(self) -> list[dict[str, Any]]: ...
    @property
    def views_coverage(self) -> Optional[float]: ...
    @property
    def views_standard_error(self) -> Optional[float]: ...
    @property
    def views_histogram(self) -> Optional[list[float]]: ...

def audit(
    target: Union[Plan, Mesh, StrPath],
    viewpoints: Union[npt.ArrayLike, StrPath, None] = None,
    *,
    points: Optional[int] = None,
    seed: Optional[int] = None,
    fov: Optional[Sequence[float]] = None,
    clearance: Optional[float] = None,
    max_range: Optional[float] = None,
    min_range: Optional[float] = None,
    max_incidence: Optional[float] = None,
    two_sided: bool = False,
    patch_size: Optional[float] = None,
    scale: Optional[float] = None,
    units: Optional[str] = None,
    up: Optional[str] = None,
    max_triangles: Optional[int] = None,
    views_per_point: Optional[int] = None,
    triangulation_angle: Optional[Sequence[float]] = None,
) -> Audit: ...
