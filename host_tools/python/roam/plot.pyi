import os
from typing import Any, Optional, Sequence, Union

import numpy.typing as npt

from . import Model, Scene

def field(ax: Any, scene_or_model: Union[Scene, Model], *, scene: Optional[Scene] = ...,
          range: Optional[Sequence[float]] = ..., resolution: int = ..., density: float = ...,
          method: Optional[str] = ..., regions: bool = ...,
          demos: Optional[Sequence[npt.ArrayLike]] = ...,
          rollouts: Optional[Sequence[Sequence[float]]] = ..., dt: float = ...,
          steps: int = ...) -> Any: ...
def png(scene_or_model: Union[Scene, Model], path: Union[str, os.PathLike[str]], *,
        scene: Optional[Scene] = ..., demos: Optional[Sequence[npt.ArrayLike]] = ...,
        rollouts: bool = ..., width: int = ..., height: int = ...) -> None: ...
