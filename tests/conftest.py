import math

import pytest

from gyrodyn.reproduce.koshlyakov1959 import PUBLISHED


@pytest.fixture
def paper():
    """Koshlyakov 1959, sect. 4: the printed intermediate quantities."""
    return dict(
        p2=PUBLISHED["p2"],
        Omega0_sq=PUBLISHED["Omega0_sq"],
        nu2=PUBLISHED["nu2"],
        latitude_rad=math.radians(80.0),
        period_s=240.0,
    )
