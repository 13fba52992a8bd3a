"""The typed values that queries and bodies share. Bodies are strict: a JSON number where a number is
meant (not "5" nor true), a JSON boolean where a boolean is."""

from typing import Annotated

from pydantic import Field, Strict

from whitecap.limits import T_MAX

SimTime = Annotated[float, Field(ge=-T_MAX, le=T_MAX, allow_inf_nan=False,
                                 description=f"sim time, s, within +-{T_MAX:g}; omitted: now")]
StrictSimTime = Annotated[SimTime, Strict()]
StrictRate = Annotated[float, Strict(), Field(ge=0.0, allow_inf_nan=False)]
