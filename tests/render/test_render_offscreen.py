"""The NumPy offscreen renderer: a glint towards the sun's mirror direction, a calm sea that mirrors the
sky, foam that whitens the sea over the fraction its coverage says, finite pictures far from the
origin."""

import dataclasses
import math

import numpy as np
import pytest
from metrics import luminance
from pictures import keep

from whitecap import Ocean, SeaState
from whitecap.render import Camera, Sun, View
from whitecap.render.lighting import mean_fresnel, roughness_floor
from whitecap.render.numpy_renderer import NumpyRenderer
from whitecap.render.scene import scene_from_ocean

WIDTH, HEIGHT = 256, 144


def scene(device: str, sea: SeaState, t: float = 20.0, **settings):
    with Ocean(sea, device=device, **{"size": 128, "patch": 400.0, **settings}) as ocean:
        return scene_from_ocean(ocean, t)


def test_the_glint_lies_near_the_suns_mirror_direction(device, tmp_path):
    sea_scene = scene(device, SeaState(spectrum="jonswap", wind_speed=8.0, fetch=50e3), cascades=2)
    for azimuth in (0.0, 35.0):
        sun = Sun(elevation=12.0, azimuth=azimuth)
        view = View(Camera((0.0, 0.0, 40.0), yaw=azimuth + 10.0, pitch=-15.0), WIDTH, HEIGHT, sun)
        layers = NumpyRenderer().layers(sea_scene, view)
        keep(layers.image, tmp_path, f"offscreen_glint_{azimuth:.0f}")
        assert np.isfinite(layers.radiance).all()
        light = np.where(layers.water, luminance(layers.radiance), -np.inf)
        brightest = light >= np.quantile(light[layers.water], 0.995)
        # the glitter column: the sun's azimuth, from its mirror point up towards the horizon
        d = layers.directions[brightest]
        azimuths = np.degrees(np.arctan2(d[:, 1], d[:, 0]))
        elevations = np.degrees(np.arcsin(d[:, 2]))
        assert abs(np.median(azimuths) - azimuth) < 2.0, np.median(azimuths)
        assert np.all(np.abs(azimuths - azimuth) < 8.0)
        assert np.all((elevations > -sun.elevation - 4.0) & (elevations < 0.0))
        # and the glint is far brighter than the water looking away from it
        assert np.median(light[brightest]) > 5.0 * np.median(light[layers.water])


def test_a_calm_sea_mirrors_the_sky(device, tmp_path):
    calm = scene(device, SeaState(spectrum="phillips", wind_speed=0.0))
    view = View(Camera((0.0, 0.0, 10.0), yaw=60.0, pitch=0.0), WIDTH, HEIGHT, Sun(20.0, 0.0))
    layers = NumpyRenderer().layers(calm, view)
    keep(layers.image, tmp_path, "offscreen_calm")
    d = layers.directions
    water = layers.water & (d[..., 2] < -0.02)
    # the pixel whose ray is the mirror image of this one sees the sky the water reflects
    rows, cols = np.nonzero(water)
    horizon = (HEIGHT - 1) / 2.0
    mirror_rows = np.round(2 * horizon - rows).astype(int)
    inside = (mirror_rows >= 0) & (mirror_rows < HEIGHT)
    reflected = luminance(layers.radiance[rows[inside], cols[inside]])
    sky = luminance(layers.radiance[mirror_rows[inside], cols[inside]])
    cosine = -d[rows[inside], cols[inside], 2]
    # Cox and Munk's clean calm sea still has slopes: the mirror's Fresnel averaged over them
    floor = roughness_floor(calm.slope_variance(), np.zeros(2), calm.wind_speed, calm.wind_direction)
    azimuth = math.radians(60.0)
    fresnel = mean_fresnel(cosine, np.sqrt(floor[0] * math.cos(azimuth) ** 2 + floor[1] * math.sin(azimuth) ** 2))
    assert np.corrcoef(reflected, fresnel * sky)[0, 1] > 0.98
    assert np.all(reflected >= 0.9 * fresnel * sky)  # the reflection, plus light from inside the water
    assert np.median(np.abs(reflected - fresnel * sky) / reflected) < 0.35


def test_foam_whitens_the_sea_where_its_coverage_says(device, tmp_path):
    sea = SeaState(spectrum="phillips", wind_speed=20.0)
    foamy = scene(device, sea, t=30.0, chop=3.0, patch=200.0)
    # the coverage as the renderer reads it (the coarsest cascade's blended reads), to look down on its peak
    points = np.stack(np.meshgrid(np.arange(0.0, 200.0), np.arange(0.0, 200.0)), axis=-1).reshape(-1, 2)
    peak = points[np.argmax(foamy.read(0, "surface", points, np.zeros(2))[:, 4])]
    view = View(Camera((*peak, 12.0), yaw=150.0, pitch=-89.0), WIDTH, HEIGHT, Sun(40.0, 0.0))
    bare = dataclasses.replace(foamy, cascades=tuple(dataclasses.replace(c, foam=np.zeros_like(c.foam))
                                                      for c in foamy.cascades))
    with_foam, without = NumpyRenderer().layers(foamy, view), NumpyRenderer().layers(bare, view)
    keep(with_foam.image, tmp_path, "offscreen_foam")
    water = with_foam.water
    coverage = foamy.read(0, "surface", with_foam.world[water] - peak, peak)[:, 4]
    gain = luminance(with_foam.radiance[water]) - luminance(without.radiance[water])
    # white over the fraction of each texel its coverage says: most dense pixels, strongly on average
    dense = coverage > 0.5
    assert dense.sum() > 10, "the test sea must hold dense foam in view"
    assert (gain[dense] > 1e-3).mean() > 0.8 * coverage[dense].mean() and np.mean(gain[dense]) > 0.05
    sparse = coverage < 0.01  # foam there covers under 1 %
    assert sparse.sum() > 100 and (np.abs(gain[sparse]) > 1e-3).mean() < 0.1


def test_far_from_the_origin_the_picture_has_no_holes(device, tmp_path):
    sea_scene = scene(device, SeaState(spectrum="jonswap", wind_speed=10.0, fetch=100e3), cascades=2)
    pictures = {}
    for name, x in (("home", 0.0), ("far", 1.0e6)):
        view = View(Camera((x, 0.7 * x, 15.0), yaw=30.0, pitch=-10.0), WIDTH, HEIGHT, Sun(25.0, 100.0))
        pictures[name] = NumpyRenderer().layers(sea_scene, view)
        assert np.isfinite(pictures[name].radiance).all()
    keep(pictures["far"].image, tmp_path, "offscreen_1000km")
    below = pictures["home"].directions[..., 2] < -math.sin(math.radians(1.0))
    for layers in pictures.values():
        assert layers.water[below].mean() > 0.999
    assert not np.array_equal(pictures["home"].image, pictures["far"].image)
