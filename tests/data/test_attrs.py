"""Issue 11 item 4: every variable says what it is in a short label and in a sentence.

xarray labels a plot's axis or colour bar ``long_name [units]``: a long name of a whole
sentence ran off the figure. The short ``long_name`` is the label, ``description`` the
sentence, and a written file carries both.
"""

import numpy as np
import xarray as xr

from slipgait.data.attrs import DATASET_VARIABLES, LONG_NAME_MAX, VARIABLE_ATTRS, apply_cf_attrs

# variables with no unit by nature: codes with flag_values (CF: flags take no units) and the
# string labels of the gait and pair dimensions
UNITLESS_LABELS = {"gait", "pair"}


def test_every_variable_has_units_a_short_long_name_and_a_description():
    assert len(VARIABLE_ATTRS) > 50  # the registry, not an empty table
    for name, attrs in VARIABLE_ATTRS.items():
        long_name = attrs.get("long_name", "")
        assert 0 < len(long_name) <= LONG_NAME_MAX, (name, long_name)
        assert LONG_NAME_MAX <= 40
        description = attrs.get("description", "")
        assert len(description) >= len(long_name), (name, description)
        if "flag_values" in attrs or name in UNITLESS_LABELS:
            assert "units" not in attrs, name
        else:
            assert attrs.get("units"), name


def test_every_dataset_variable_is_registered():
    for kind, names in DATASET_VARIABLES.items():
        for name in names:
            assert name in VARIABLE_ATTRS, (kind, name)


def test_long_names_tell_the_variables_of_a_dataset_apart():
    # the plot labels of two variables of one dataset must differ; the atlas's two planes
    # hold the same quantities over (alpha, k) and over (alpha, E): their dims tell them apart
    for kind, names in DATASET_VARIABLES.items():
        if kind == "atlas":
            names = [name for name in names if name.endswith("_k")]
        labels = [VARIABLE_ATTRS[name]["long_name"] for name in names]
        assert len(set(labels)) == len(labels), (kind, sorted(labels))


def test_xarray_plot_label_is_short():
    ds = apply_cf_attrs(
        xr.Dataset({"viability": (("point",), np.zeros(3))}, coords={"alpha": [60.0]})
    )
    from xarray.plot.utils import label_from_attrs

    label = label_from_attrs(ds["viability"])
    assert label.replace("\n", " ") == "viability width [degree]"
    assert ds["viability"].attrs["description"].startswith("length of the longest")
