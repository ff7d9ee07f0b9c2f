"""Regular and irregular linear seas, current and wave-zone kinematics at moving points.

The kinematics the strip-theory load model needs ("an adequate description of the wave kinematics
in the wave zone"): elevation, velocity, local acceleration and dynamic pressure at the
buoyancy centre of each sub-element, wherever it is, including above Z = 0. See docs/waves.md.
"""

from floatline.waves.components import WaveComponents, regular_wave
from floatline.waves.current import Current
from floatline.waves.discretise import discretise
from floatline.waves.dispersion import angular_frequency, wave_length, wave_number
from floatline.waves.sea import Kinematics, Sea, WaveZone
from floatline.waves.spectra import (
    JONSWAP,
    PiersonMoskowitz,
    Spectrum,
    TabulatedSpectrum,
    Torsethaugen,
    dnv_gamma,
    jonswap,
    pierson_moskowitz,
    tabulated_spectrum,
    torsethaugen,
)
from floatline.waves.spreading import CosineSpreading

__all__ = [
    "JONSWAP",
    "CosineSpreading",
    "Current",
    "Kinematics",
    "PiersonMoskowitz",
    "Sea",
    "Spectrum",
    "TabulatedSpectrum",
    "Torsethaugen",
    "WaveComponents",
    "WaveZone",
    "angular_frequency",
    "discretise",
    "dnv_gamma",
    "jonswap",
    "pierson_moskowitz",
    "regular_wave",
    "tabulated_spectrum",
    "torsethaugen",
    "wave_length",
    "wave_number",
]
