"""Physical constants shared by the sea-state physics (SI units)."""

GRAVITY = 9.81  # m/s²
SURFACE_TENSION = 0.074  # σ, N/m (clean water, ~20 °C)
WATER_DENSITY = 1000.0  # ρ, kg/m³
KINEMATIC_TENSION = SURFACE_TENSION / WATER_DENSITY  # σ/ρ, m³/s²

# U10 ωp / g of a fully developed sea. MATH.md §Spectra: the Pierson–Moskowitz peak is ωp = 0.877 g/U for U
# at 19.5 m, which is 0.855 g/U10 (Triton); whitecap's wind_speed is U10.
FULLY_DEVELOPED_WAVE_AGE = 0.855

# Winds below this (m/s) are calm: a Pierson–Moskowitz sea at 1 mm/s has Hs ≈ 2e-8 m and
# ωp ≈ 9e3 rad/s; slower winds would push ωp = 0.855 g/U towards overflow.
CALM_WIND = 1e-3
