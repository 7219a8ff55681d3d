import numpy as np
import pytest
import torch

from griha.models import ModelUnavailableError
from griha.models.depth_infer import DepthPredictor, export_weights
from griha.models.losses.depth import DepthNormalisation
from griha.models.nets.densedepth import DenseDepth


@pytest.fixture(scope="module")
def weights(tmp_path_factory):
    torch.manual_seed(0)
    net = DenseDepth("densenet121", decoder_width=0.125)
    path = tmp_path_factory.mktemp("w") / "depth.pt"
    export_weights(net, path, normalisation=DepthNormalisation("inverse", 0.1, 10.0),
                   image_size=[64, 48], meta={"note": "test"})
    return path


def test_export_is_fp16_and_round_trips(weights):
    blob = torch.load(weights, weights_only=True)
    assert blob["net"] == {"encoder": "densenet121", "decoder_width": 0.125}
    assert all(v.dtype == torch.float16 for v in blob["state_dict"].values()
               if v.is_floating_point())
    pred = DepthPredictor.from_weights(weights)
    assert pred.image_size == (64, 48)
    assert pred.net.bottleneck.out_channels == 128


def test_predict_returns_metres_at_input_size_batched(weights):
    predictor = DepthPredictor.from_weights(weights, batch_size=2)
    rng = np.random.default_rng(0)
    images = [rng.integers(0, 255, (48, 64, 3), dtype=np.uint8),
              rng.integers(0, 255, (30, 40, 3), dtype=np.uint8),
              rng.integers(0, 255, (96, 128, 3), dtype=np.uint8)]
    out = predictor.predict(images)
    assert [d.shape for d in out] == [(48, 64), (30, 40), (96, 128)]
    assert all(d.dtype == np.float32 for d in out)
    assert all(0.1 <= d.min() and d.max() <= 10.0 for d in out)
    single = DepthPredictor.from_weights(weights, batch_size=1).predict(images[1:2])[0]
    np.testing.assert_allclose(single, out[1], rtol=1e-4, atol=1e-4)


def test_missing_and_bad_weights(tmp_path, weights):
    with pytest.raises(ModelUnavailableError):
        DepthPredictor.from_weights(tmp_path / "absent.pt")
    bad = tmp_path / "bad.pt"
    torch.save({"something": 1}, bad)
    with pytest.raises(ModelUnavailableError, match="format"):
        DepthPredictor.from_weights(bad)
    with pytest.raises(ValueError, match=r"images\[0\]"):
        DepthPredictor.from_weights(weights).predict([np.zeros((4, 4), np.uint8)])


def test_focal_norm_weights_scale_each_photo_by_its_focal_length(weights, tmp_path):
    """Weights trained with ``data.focal_norm`` predict depth for that fx / W; a photo with
    twice that focal length is twice as far."""
    blob = torch.load(weights, weights_only=True)
    net = DenseDepth("densenet121", decoder_width=0.125)
    net.load_state_dict({k: v.float() for k, v in blob["state_dict"].items()})
    path = export_weights(net, tmp_path / "focal.pt", image_size=[64, 48], focal_norm=0.75,
                          normalisation=DepthNormalisation("inverse", 0.1, 10.0))
    plain, focal = DepthPredictor.from_weights(weights), DepthPredictor.from_weights(path)
    assert plain.focal_norm is None and focal.focal_norm == 0.75
    img = np.random.default_rng(1).integers(0, 255, (48, 64, 3), dtype=np.uint8)
    base = plain.predict([img])[0]
    same, far = focal.predict([img, img], focal=[0.75, 1.5])
    assert focal.predict([img])[0] == pytest.approx(base)  # no focal given: as predicted
    assert same == pytest.approx(base, rel=1e-5) and far == pytest.approx(2 * base, rel=1e-5)
    with pytest.raises(ValueError, match="focal: expected 1 values"):
        focal.predict([img], focal=[0.75, 0.75])


def test_flip_tta_is_mirror_consistent_and_averages():
    class Ramp(torch.nn.Module):  # not mirror-symmetric: output grows to the right
        def forward(self, x):
            ramp = torch.linspace(0.0, 1.0, x.shape[3])[None, None, None, :]
            return 2.0 + 20.0 * x[:, :1] * ramp

    norm = DepthNormalisation("inverse", 0.1, 10.0)
    rng = np.random.default_rng(1)
    img = rng.integers(0, 255, (48, 64, 3), dtype=np.uint8)
    plain = DepthPredictor(Ramp(), norm, (64, 48))
    tta = DepthPredictor(Ramp(), norm, (64, 48), flip_tta=True)
    a = tta.predict([img])[0]
    mirrored = tta.predict([img[:, ::-1].copy()])[0][:, ::-1]
    np.testing.assert_allclose(a, mirrored, rtol=1e-5)  # the mirror gives the mirror
    # the outputs (max_depth / depth) are averaged: by hand for the ramp
    ramp = np.linspace(0.0, 1.0, 64)[None, :]
    g = img[:, :, 0] / 255.0
    y = 0.5 * ((2.0 + 20.0 * g * ramp) + (2.0 + 20.0 * g * ramp[:, ::-1]))
    np.testing.assert_allclose(a, np.clip(10.0 / y, 0.1, 10.0), rtol=1e-4)
    assert not np.allclose(a, plain.predict([img])[0])


def test_photos_of_other_aspect_ratios_scale_by_the_vertical_focal_length():
    """A network whose output is a constant 2 m for its training focal length (fx / W = 0.75
    at 64 x 48). ``stretch``: an upright 3:4 photo of the same camera turned (48 x 64, fx / W =
    0.75 * 64 / 48) has a vertical focal length of 48 px in the photo, 48 * 48 / 64 = 36 px
    stretched to the input against 48 for a 64 x 48 photo: 2 * 36 / 48 = 1.5 m (the
    horizontal rule would give 2 * (1.0 / 0.75) = 2.67 m). ``fit``: fed at 36 x 48, its focal
    length in input pixels is the same 36 px: 1.5 m too, and the net sees 36 x 48."""
    seen = []

    class Flat(torch.nn.Module):
        def forward(self, x):
            seen.append(tuple(x.shape[-2:]))
            return torch.full((x.shape[0], 1, x.shape[2] // 2, x.shape[3] // 2), 5.0)  # 10 / 2

    norm = DepthNormalisation("inverse", 0.1, 10.0)
    land = np.zeros((48, 64, 3), np.uint8)
    upright = np.zeros((64, 48, 3), np.uint8)
    for aspect in ("stretch", "fit"):
        pred = DepthPredictor(Flat(), norm, (64, 48), focal_norm=0.75, aspect=aspect)
        a, b = pred.predict([land, upright], focal=[0.75, 0.75 * 64 / 48])
        assert a.shape == (48, 64) and b.shape == (64, 48)
        np.testing.assert_allclose(a, 2.0, rtol=1e-5)
        np.testing.assert_allclose(b, 1.5, rtol=1e-5)
    assert seen == [(48, 64), (48, 64), (48, 36)]  # stretch: one batch; fit: two
    assert DepthPredictor(Flat(), norm, (64, 48), aspect="fit").input_size_for((36, 64)) == \
        (64, 36)
    with pytest.raises(ValueError, match="aspect"):
        DepthPredictor(Flat(), norm, (64, 48), aspect="keep")
