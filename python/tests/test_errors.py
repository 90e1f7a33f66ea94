"""Errors raise the library's messages as adhfit.Error subclasses: InputError for files and
values, SettingError for refused settings, FitError for failed computations."""

import numpy as np
import pytest

import adhfit


def test_classes():
    for cls in (adhfit.InputError, adhfit.SettingError, adhfit.FitError):
        assert issubclass(cls, adhfit.Error) and issubclass(cls, Exception)


def test_missing_file_names_it(tmp_path):
    missing = tmp_path / "nowhere.csv"
    with pytest.raises(adhfit.InputError, match="nowhere.csv"):
        adhfit.read(missing)


def test_malformed_file_names_file_and_line(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("h_nm,force_nN\n1,2\n2,x\n")
    with pytest.raises(adhfit.InputError) as e:
        adhfit.read(bad)
    assert "bad.csv" in str(e.value) and "line 3" in str(e.value)


def test_fit_of_a_bad_file_names_it(tmp_path):
    bad = tmp_path / "empty.csv"
    bad.write_text("h_nm,force_nN\n")
    with pytest.raises(adhfit.InputError, match="empty.csv"):
        adhfit.fit([bad], probe=adhfit.Probe(radius=5e-6), free=["E"], model="hertz")


def test_refused_settings():
    probe = adhfit.Probe(radius=5e-6)
    curve = "data/jpk/force-save-example.jpk-force"
    # W and k_H both free (the library refuses the combination).
    with pytest.raises(adhfit.SettingError, match="W"):
        adhfit.fit(curve, scenario="data/scenarios/paper_silica.toml", free=["W", "k_H"], model="ad2")
    # A noise that is not > 0, named by its keyword.
    with pytest.raises(adhfit.SettingError, match="^noise: ") as e:
        adhfit.fit(curve, probe=probe, free=["E"], model="hertz", noise=-1.0)
    assert "--" not in str(e.value)
    # (jkr was the unknown model here until issue 28 made it one.)
    with pytest.raises(adhfit.SettingError, match="unknown model"):
        adhfit.fit(curve, probe=probe, free=["E"], model="sticky")
    with pytest.raises(adhfit.SettingError, match="^shard: ") as e:
        adhfit.fit_map(curve, probe=probe, free=["E"], model="hertz", shard="3/2")
    assert "--shard" not in str(e.value)  # (it names SLURM's --array, which is no keyword)


def test_invalid_values():
    with pytest.raises(adhfit.SettingError, match="^radius: ") as e:
        adhfit.Probe(radius=-1.0)
    assert "--radius" not in str(e.value)
    with pytest.raises(adhfit.InputError, match="paper_silica_missing.toml"):
        adhfit.Scenario.load("data/scenarios/paper_silica_missing.toml")
    with pytest.raises(adhfit.InputError):
        adhfit.Curve.from_arrays([0.0, 1.0], [0.0, np.nan], [0, 0])


def test_failed_simulation_is_a_fit_error(tmp_path):
    text = open("data/scenarios/paper_silica.toml").read()
    short = tmp_path / "short.toml"
    # A time limit far below the contact time: the interaction cannot end within it.
    short.write_text(text.replace("[integration]", "[integration]\nmax_time_s = 1e-12", 1)
                     if "[integration]" in text else text + "\n[integration]\nmax_time_s = 1e-12\n")
    with pytest.raises(adhfit.FitError, match="did not end"):
        adhfit.simulate(short)


def test_messages_name_the_python_arguments_not_the_flags():
    """The library's messages name the command line's flags; from Python they name the
    keywords (the command line's own messages are unchanged: tests/it)."""
    curve = "data/jpk/force-save-example.jpk-force"
    # No probe and no scenario: "give scenario=… or probe=adhfit.Probe(radius=R)".
    with pytest.raises(adhfit.SettingError) as e:
        adhfit.fit(curve, free=["E"])
    msg = str(e.value)
    assert "scenario=" in msg and "probe=adhfit.Probe(radius=R)" in msg, msg
    assert "--" not in msg, msg
    # A map given to fit: use fit_map.
    with pytest.raises(adhfit.Error) as e:
        adhfit.fit("data/jpk/fmt-jpk-fd_map2x2_extracted.jpk-force-map",
                   probe=adhfit.Probe(radius=5e-6), free=["E"])
    msg = str(e.value)
    assert "adhfit.fit_map" in msg and "--batch" not in msg, msg
    # A missing spring constant: spring_constant=.
    with pytest.raises(adhfit.InputError) as e:
        adhfit.read("data/jpk/fmt-jpk-fd_single-modified_2023.jpk-force")
    msg = str(e.value)
    assert "spring_constant=" in msg and "--spring-constant" not in msg, msg
    # A probe with no radius: radius=.
    with pytest.raises(adhfit.Error) as e:
        adhfit.fit(curve, probe=adhfit.Probe(poisson=0.5), free=["E"])
    msg = str(e.value)
    assert "radius=" in msg and "--radius" not in msg, msg
