"""The paper's tooling, apart from the library: the notebooks' helpers (``notebook``), the
papermill pipeline behind ``make figures`` (``pipeline``), one plotting style and byte-stable
figures (``plotting``) and ``make bench`` (``bench``). Needs the ``[paper]`` extra."""

from .._extras import require

require("paper", "matplotlib", "yaml")
