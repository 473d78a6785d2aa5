import os
from typing import List, NamedTuple, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

class Demonstration(NamedTuple):
    t: npt.NDArray[np.float64]
    position: npt.NDArray[np.float64]
    velocity: npt.NDArray[np.float64]

def load(path: Union[str, os.PathLike[str]], demos: Optional[Sequence[int]] = ...,
         subsample: int = ...) -> List[Demonstration]: ...
