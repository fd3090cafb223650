"""spbpm.read_exr, write_exr and compare."""
import numpy as np
import pytest

import spbpm


def test_write_and_read_every_layer(tmp_path):
    rng = np.random.default_rng(1)
    image = rng.random((5, 7, 3), dtype=np.float32)
    direct = rng.random((5, 7, 3)).astype(np.float64)  # converted
    error = rng.random((5, 7), dtype=np.float32)
    path = str(tmp_path / "layers.exr")
    spbpm.write_exr(path, image, {"direct": direct, "error.Y": error})
    layers = spbpm.read_exr(path)
    assert set(layers) == {"", "direct", "error.Y"}
    np.testing.assert_array_equal(layers[""], image)
    np.testing.assert_array_equal(layers["direct"], direct.astype(np.float32))
    np.testing.assert_array_equal(layers["error.Y"], error)
    assert layers[""].dtype == np.float32 and layers[""].shape == (5, 7, 3)


def test_write_exr_rejects_arrays_of_another_shape(tmp_path):
    with pytest.raises(ValueError, match="H x W x 3"):
        spbpm.write_exr(str(tmp_path / "a.exr"), np.zeros((4, 4)))
    with pytest.raises(ValueError, match="layer 'direct' is 3x4"):
        spbpm.write_exr(str(tmp_path / "a.exr"), np.zeros((4, 4, 3)), {"direct": np.zeros((4, 3, 3))})


def test_read_exr_names_the_file_it_cannot_read(tmp_path):
    (tmp_path / "junk.exr").write_bytes(b"not an exr")
    with pytest.raises(RuntimeError, match="junk.exr"):
        spbpm.read_exr(str(tmp_path / "junk.exr"))


def test_compare_is_the_accuracy_metric_on_arrays_and_paths(tmp_path):
    reference = np.full((4, 4, 3), 0.5, dtype=np.float32)
    image = reference * 1.1
    c = spbpm.compare(image, reference)
    # Every pixel 10 % too bright: (0.1 Y)^2 / (Y^2 + (0.01 Y)^2) per pixel.
    assert c.relative_rms_error == pytest.approx(0.1 / np.sqrt(1 + 1e-4), rel=1e-6)
    assert c.mean_luminance_ratio == pytest.approx(1.1, rel=1e-6)
    assert float(c) == c.relative_rms_error
    spbpm.write_exr(str(tmp_path / "ref.exr"), reference)
    assert spbpm.compare(image, tmp_path / "ref.exr").relative_rms_error == c.relative_rms_error
    with pytest.raises(ValueError, match="4x4"):
        spbpm.compare(np.zeros((2, 2, 3)), reference)
