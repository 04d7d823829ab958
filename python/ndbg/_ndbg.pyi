"""Type stubs of the native module (python/src/lib.rs). Answers are the dicts and
lists of the command line's JSON: see `ndbg plan --json` and friends."""

from collections.abc import Mapping
from os import PathLike
from typing import Any, Literal, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

DEFAULT_TOLERANCE: float

class Error(Exception):
    """An error ndbg reports, with the command line's message."""

    kind: Literal["input", "part", "overlap", "usage", "time_limit"]

MeshLike = Union[Any, Tuple[npt.ArrayLike, npt.ArrayLike]]
Json = Any

class Assembly:
    """An assembly loaded by ndbg; its NDBG is built at the first question."""

    @property
    def names(self) -> list[str]: ...
    @property
    def notes(self) -> list[str]: ...
    @property
    def planar(self) -> bool: ...
    @staticmethod
    def from_meshes(meshes: Mapping[str, MeshLike], **options: Any) -> "Assembly": ...
    def plan(
        self,
        strategy: Literal["single", "min-moving", "balanced", "min-floats"] = "single",
        two_step: bool = False,
        turn: bool = False,
    ) -> dict[str, Json]: ...
    def guarantee(
        self,
        strategy: Literal["single", "min-moving", "balanced", "min-floats"] = "single",
        samples: int = 200,
        seed: int = 1,
    ) -> dict[str, Json]: ...
    def partitions(self, motion: Literal["translation", "local"] = "translation") -> dict[str, Json]: ...
    def andor(
        self,
        allow_disconnected: bool = False,
        max_nodes: int = 100_000,
        weights: Tuple[float, float] = (1.0, 1.0),
        motion: Literal["translation", "local"] = "translation",
    ) -> dict[str, Json]: ...
    def connections(self) -> dict[str, Json]: ...
    def grasp(self) -> dict[str, Json]: ...
    def blocking(self, directions: npt.NDArray[np.float64]) -> list[dict[str, Json]]: ...
    def validate(self, plan: Union[dict[str, Json], str]) -> dict[str, Json]: ...
    def view(self, out: Union[str, PathLike[str]], plan: Union[dict[str, Json], str, None] = None) -> dict[str, Json]: ...
    def export_gltf(self, out: Union[str, PathLike[str]], plan: Union[dict[str, Json], str, None] = None) -> dict[str, Json]: ...
    def meshes(self) -> dict[str, Tuple[npt.NDArray[np.float64], npt.NDArray[np.int64]]]: ...
    def pieces(self) -> dict[str, Json]: ...
    def __len__(self) -> int: ...

def load(
    path: Union[str, PathLike[str]],
    *,
    tolerance: float = ...,
    scale: float = 1.0,
    segments: int = 16,
    packages: Mapping[str, Union[str, PathLike[str]]] = ...,
    decompose: Literal["exact", "approx"] = "exact",
    pieces: Literal["auto", "faces"] = "auto",
    interference: float = 0.0,
    units: Optional[Literal["mm", "cm", "m", "in"]] = None,
    rotate: Optional[Sequence[float]] = None,
    all_pairs: bool = False,
) -> Assembly: ...
def from_meshes(
    meshes: Mapping[str, MeshLike],
    *,
    name: str = "assembly",
    tolerance: float = ...,
    scale: float = 1.0,
    decompose: Literal["exact", "approx"] = "exact",
    pieces: Literal["auto", "faces"] = "auto",
    interference: float = 0.0,
    units: Optional[Literal["mm", "cm", "m", "in"]] = None,
    rotate: Optional[Sequence[float]] = None,
    all_pairs: bool = False,
) -> Assembly: ...
