from typing import Any, List, Optional, Sequence, Tuple, Union, overload

import numpy.typing as npt

from . import Model, Scene

Field = Union[Model, Scene]
Samples = Union[npt.ArrayLike, Sequence[npt.ArrayLike]]

def rmse(field: Field, positions: Samples, velocities: Samples, scene: Optional[Scene] = ...) -> float: ...
def edot(field: Field, positions: Samples, velocities: Samples, scene: Optional[Scene] = ...) -> float: ...
@overload
def dtwd(field: Field, demo: npt.NDArray[Any], start_index: int = ..., dt: float = ..., steps: int = ...,
         scene: Optional[Scene] = ...) -> float: ...
@overload
def dtwd(field: Field, demo: Sequence[npt.ArrayLike], start_index: int = ..., dt: float = ...,
         steps: int = ..., scene: Optional[Scene] = ...) -> List[float]: ...
def dtw(a: npt.ArrayLike, b: npt.ArrayLike) -> float: ...
def direction_bound(train_positions: Samples, train_velocities: Samples, test_positions: Samples,
                    test_velocities: Samples, neighbours: Sequence[int] = ...) -> Tuple[float, int]: ...
