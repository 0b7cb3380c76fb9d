"""Interactive explorers (ipywidgets): sliders → a tested update callback → a redrawn matplotlib figure.

Each explorer is an :class:`Explorer`: ``values`` holds the current control values, ``update(**values)`` is the
callback the sliders call (it redraws and returns ``info``, the quantities it computed), ``drawn(gid)`` reads
the drawn geometry back from matplotlib, and ``widget`` (built on first use; needs ``ipywidgets``) holds the
controls, a status line and the figure as a PNG image — no interactive matplotlib backend is needed, so it
runs in JupyterLab, VS Code and Colab alike. Displayed in a notebook, an explorer also carries a static PNG of
its current state, so a saved notebook shows the figure without a kernel.

* :func:`euler_explorer` — Euler-angle sliders driving a triad, with σ_min of the angle-rate map and a gimbal-lock
  light (§3.3.2, Eq. 3.82);
* :func:`dh_explorer` — θ, d, a, α sliders redrawing the four-step DH construction (Fig. 3.21, Eq. 3.162);
* :func:`ik_2r_explorer` — a 2R arm reaching a target you move, elbow up/down, the workspace and the live
  manipulability ellipse (Eqs. 3.170–3.189, 3.212);
* :func:`icr_explorer` — wheel axle directions → axle lines → the common centre (Figs. 3.6–3.7, Eqs. 3.19–3.24);
* :func:`differential_drive_explorer`, :func:`bicycle_explorer` — wheel speeds or speed and steering angle →
  the arc and its centre (Fig. 3.8, Eqs. 3.35–3.47).
"""

from __future__ import annotations

import base64
import io
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..closed_form import planar_2r_ik, planar_2r_jacobian
from ..errors import KinematicsError, UnreachableError
from ..mobile import Bicycle, DifferentialDrive
from ..spatial import euler_to_matrix, rot_x, rot_y, rot_z
from ..spatial.euler import ORDERS
from ..validation import check_array, check_choice, check_flag, check_scalar
from ._axes import detached_figure, drawn, gids
from .chains import dh_steps, plot_chain, plot_dh_construction
from .ellipses import ellipse_axes, plot_ellipse
from .frames import plot_transform
from .mobile import plot_bicycle, plot_differential_drive, plot_icr, wheel_layout
from .workspace import plot_annulus

LIGHTS = {"green": "#2ca02c", "amber": "#ff9f1c", "red": "#d62728"}
"""Colours of the status lights."""


@dataclass(frozen=True)
class Control:
    """One control of an explorer: a slider, a choice or a check box.

    Parameters
    ----------
    name : str
        The keyword the value is passed to ``Explorer.update`` and to the drawing callback under.
    value : float, int, str or bool
        The initial value.
    kind : {"float", "int", "choice", "bool"}, default "float"
        "float": a slider from ``low`` to ``high`` in steps of ``step``; "int": an integer slider from ``low``
        to ``high``; "choice": toggle buttons, one per option; "bool": a check box.
    low, high : float
        The range of a slider, ends included; default 0.0 and 1.0.
    step : float, default 0.01
        The step of a "float" slider.
    options : tuple of str, default ()
        The values of a "choice".
    label : str, default ""
        Text shown beside the control; "" shows ``name``.
    """

    name: str
    value: Any
    kind: str = "float"
    low: float = 0.0
    high: float = 1.0
    step: float = 0.01
    options: tuple[str, ...] = ()
    label: str = ""

    def check(self, value: Any) -> Any:
        """Validate a value for this control.

        Parameters
        ----------
        value : float, int, str or bool
            The candidate value.

        Returns
        -------
        float, int, str or bool
            ``value`` as the control holds it: a float, an int (for "int"), one of ``options`` or a bool.

        Raises
        ------
        KinematicsError
            Naming the control and what it accepts, if ``value`` is not one of ``options``, not a bool for
            "bool", not a finite number in [``low``, ``high``] for a slider, or not a whole number for "int".
        """
        what = f"{self.name} ({self.label or self.kind})"
        if self.kind == "choice":
            return check_choice(value, what, self.options)
        if self.kind == "bool":
            return check_flag(value, what)
        number = check_scalar(value, what)
        if not self.low - 1e-12 <= number <= self.high + 1e-12:
            raise KinematicsError(f"{what} must lie in [{self.low:g}, {self.high:g}]; got {number:g}")
        if self.kind == "int":
            if number != round(number):
                raise KinematicsError(f"{what} must be an integer; got {value!r}")
            return round(number)
        return number


@dataclass
class Explorer:
    """An interactive figure: ``controls`` → ``update(**values)`` → ``draw(ax, **values)`` on ``figure``.

    On construction the explorer checks the controls' initial values and draws once. The figure is not managed
    by pyplot: it is shown as a PNG (:meth:`png`), in the live ``widget`` or when the explorer is displayed.

    Parameters
    ----------
    title : str
        Shown in the widget between the controls and the figure.
    controls : sequence of Control
        The controls, in the order shown.
    draw : callable
        ``draw(ax, **values) -> dict``: draws on the cleared axes, with one keyword per control, and returns
        ``info``, what it computed (poses, centres, singular values …).
    figsize : tuple of float, default (6.0, 5.0)
        ``(width, height)`` of the figure [inch].
    dim : {2, 3}, default 2
        The axes' dimension.
    status : callable, optional
        ``status(info) -> (light, text)``: the status line at the foot of the figure, ``light`` one of "green",
        "amber" and "red"; None shows none.

    Attributes
    ----------
    values : dict
        The current value of every control, by name.
    info : dict
        What the last ``draw`` returned, with ``"light"`` and ``"status"`` added ("" without ``status``).
    figure : matplotlib.figure.Figure
        The figure.
    ax : matplotlib.axes.Axes
        Its axes, 2D or 3D.

    Raises
    ------
    KinematicsError
        If ``controls`` is not a list of ``Control``, or a control's initial value is not valid for it (see
        ``Control.check``).
    """

    title: str
    controls: Sequence[Control]
    draw: Callable[..., dict[str, Any]]
    figsize: tuple[float, float] = (6.0, 5.0)
    dim: int = 2
    status: Callable[[dict[str, Any]], tuple[str, str]] | None = None
    values: dict[str, Any] = field(init=False)
    info: dict[str, Any] = field(init=False, default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.controls, (list, tuple)) or not all(isinstance(c, Control) for c in self.controls):
            raise KinematicsError(f"controls must be a list of Control; got {self.controls!r:.60}")
        self._controls = {c.name: c for c in self.controls}
        self.values = {c.name: c.check(c.value) for c in self.controls}
        self.figure = detached_figure(self.figsize)
        self.ax = self.figure.add_subplot(projection="3d" if self.dim == 3 else None)
        self.figure.subplots_adjust(bottom=0.15 if self.dim == 2 else 0.06)  # room for the status line
        self._widget: Any = None
        self._image: Any = None
        self._status: Any = None
        self._status_artists: list[Any] = []
        self.update()

    def __repr__(self) -> str:
        values = ", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v!r}" for k, v in self.values.items())
        return f"<{type(self).__name__} {self.title!r}: {values}>"

    # -- the callback -------------------------------------------------------------------------------
    def update(self, **values: Any) -> dict[str, Any]:
        """Set the controls named in ``values`` (the others keep theirs), redraw, and return ``info``.

        This is what the sliders call; the live widget's picture is refreshed when it has been built.

        Parameters
        ----------
        **values : float, int, str or bool
            New values of controls, by name.

        Returns
        -------
        dict
            ``info``: what ``draw`` returned, with ``"light"`` and ``"status"``.

        Raises
        ------
        KinematicsError
            If a name is not a control's, or a value is not valid for its control (see ``Control.check``).
        """
        for name, value in values.items():
            if name not in self._controls:
                raise KinematicsError(f"update takes the controls {sorted(self._controls)}; got {name!r}")
            self.values[name] = self._controls[name].check(value)
        self.ax.cla()
        self.info = self.draw(self.ax, **self.values)
        light, text = self.status(self.info) if self.status else ("", "")
        self.info.setdefault("light", light)
        self.info.setdefault("status", text)
        for artist in self._status_artists:
            artist.remove()
        self._status_artists = []
        if light in LIGHTS:  # the status line is part of the picture, so the static PNG shows it too
            self._status_artists = [
                self.figure.text(0.015, 0.01, "●", color=LIGHTS[light], fontsize=15, va="bottom", gid="light"),
                self.figure.text(0.055, 0.018, text, fontsize=9, va="bottom", gid="status"),
            ]
        if self.dim == 2:
            self.ax.grid(alpha=0.25)
        if self._image is not None:
            self._refresh()
        return self.info

    def drawn(self, gid: str) -> NDArray[np.float64]:
        """The coordinates drawn by an artist on the explorer's axes (see :func:`~kinematics.plotting.drawn`).

        Parameters
        ----------
        gid : str
            The artist's gid (see :meth:`gids`).

        Returns
        -------
        ndarray
            The coordinates, read back from matplotlib.

        Raises
        ------
        KinematicsError
            If no artist on the axes has ``gid``.
        """
        return drawn(self.ax, gid)

    def gids(self) -> list[str]:
        """The gids of the artists drawn on the explorer's axes.

        Returns
        -------
        list of str
            The gids (the status line, drawn on the figure, is not among them).
        """
        return gids(self.ax)

    # -- output -------------------------------------------------------------------------------------
    def png(self, tight: bool = True) -> bytes:
        """The figure in its current state as a PNG image, rendered by Agg at the figure's dpi.

        Parameters
        ----------
        tight : bool, default True
            Trim the margins: a second drawing pass, which the live widget skips (it halves the time a
            slider takes to redraw).

        Returns
        -------
        bytes
            The PNG file's content.
        """
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        FigureCanvasAgg(self.figure)
        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png", bbox_inches="tight" if tight else None)
        return buffer.getvalue()

    def _status_html(self) -> str:
        return f"<b>{self.title}</b>"

    @property
    def widget(self) -> Any:
        """The ipywidgets box of the controls, the title and the figure with its status line, built on first use.

        Needs ``ipywidgets`` (an ImportError without it).
        """
        if self._widget is None:
            import ipywidgets as w

            rows = []
            for control in self.controls:
                rows.append(self._make_control(w, control))
            self._status = w.HTML(self._status_html())
            self._image = w.Image(value=self.png(tight=False), format="png", layout=w.Layout(max_width="100%"))
            self._widget = w.VBox([w.VBox(rows), self._status, self._image])  # controls, title, picture
        return self._widget

    def _make_control(self, w: Any, control: Control) -> Any:
        style = {"description_width": "initial"}
        value = self.values[control.name]
        description = control.label or control.name
        if control.kind == "choice":
            box = w.ToggleButtons(options=list(control.options), value=value, description=description, style=style)
        elif control.kind == "bool":
            box = w.Checkbox(value=value, description=description, style=style)
        elif control.kind == "int":
            box = w.IntSlider(value=value, min=int(control.low), max=int(control.high), step=1,
                              description=description, style=style, continuous_update=False)
        else:
            box = w.FloatSlider(value=value, min=control.low, max=control.high, step=control.step,
                                description=description, style=style, continuous_update=False, readout_format=".3f",
                                layout=w.Layout(width="60%"))
        box.observe(lambda change, name=control.name: self.update(**{name: change["new"]}), names="value")
        return box

    def controls_widgets(self) -> dict[str, Any]:
        """The control widgets by name, building ``widget`` if needed.

        Returns
        -------
        dict
            Control name → its ipywidgets widget (a slider, toggle buttons or a check box).
        """
        rows = self.widget.children[0].children
        return {control.name: row for control, row in zip(self.controls, rows, strict=True)}

    def _refresh(self) -> None:
        self._image.value = self.png(tight=False)
        self._status.value = self._status_html()

    def _repr_mimebundle_(self, include: Any = None, exclude: Any = None) -> dict[str, Any]:
        """The live widget where ipywidgets runs, with a static PNG of the current state beside it (what a saved
        notebook shows without a kernel) and a text line."""
        bundle: dict[str, Any] = {
            "text/plain": repr(self),
            "image/png": base64.b64encode(self.png()).decode("ascii"),
        }
        try:
            live = self.widget._repr_mimebundle_()
        except ImportError:  # no ipywidgets: the static figure only
            return bundle
        bundle.update({key: value for key, value in (live or {}).items() if key != "text/plain"})
        return bundle

    def show(self) -> None:
        """Display the explorer (in a notebook: the widget, or the static figure where widgets do not run)."""
        from IPython.display import display

        display(self)


# -- Euler angles -------------------------------------------------------------------------------------------
_AXES = {"X": np.array([1.0, 0.0, 0.0]), "Y": np.array([0.0, 1.0, 0.0]), "Z": np.array([0.0, 0.0, 1.0])}
_ROT = {"X": rot_x, "Y": rot_y, "Z": rot_z}
GIMBAL_RED = 0.05
"""σ_min of the Euler-rate map below which the light is red (gimbal lock)."""
GIMBAL_AMBER = 0.3
"""… and below which it is amber (close to it)."""


def euler_rate_map(angles: ArrayLike, order: str = "ZYX", frame: str = "current") -> NDArray[np.float64]:
    """The map E from the rates of Euler angles to the angular velocity, ω = E (α̇, β̇, γ̇), in world axes.

    Its columns are the three gimbal axes; at gimbal lock two of them line up and σ_min(E) = 0 (Eq. 3.82).

    Parameters
    ----------
    angles : array_like, shape (3,)
        The Euler angles (α, β, γ) [rad], with the conventions of ``kinematics.euler_to_matrix``.
    order : str, default "ZYX"
        The axes of the three rotations, e.g. "ZYX" or "ZYZ" (one of ``kinematics.spatial.euler.ORDERS``).
    frame : {"current", "fixed"}, default "current"
        "current": each rotation about an axis of the frame the earlier ones made, R = R1(α) R2(β) R3(γ);
        "fixed": about the world axes, R = R3(γ) R2(β) R1(α).

    Returns
    -------
    ndarray, shape (3, 3)
        E, [rad/s] of ω per [rad/s] of the rates.

    Raises
    ------
    KinematicsError
        If ``angles`` is not finite or of a wrong shape, or ``order`` or ``frame`` is not one of its choices.
    """
    a, b, c = check_array(angles, "angles", (3,), batch=False)
    order = check_choice(order, "order", ORDERS)
    frame = check_choice(frame, "frame", ("current", "fixed"))
    first, second, third = order[0], order[1], order[2]
    if frame == "current":  # R = R1(α) R2(β) R3(γ): ω = α̇ e1 + β̇ R1 e2 + γ̇ R1 R2 e3
        R1 = _ROT[first](a)
        columns = [_AXES[first], R1 @ _AXES[second], R1 @ _ROT[second](b) @ _AXES[third]]
    else:  # R = R3(γ) R2(β) R1(α): ω = γ̇ e3 + β̇ R3 e2 + α̇ R3 R2 e1
        R3 = _ROT[third](c)
        columns = [R3 @ _ROT[second](b) @ _AXES[first], R3 @ _AXES[second], _AXES[third]]
    return np.column_stack(columns)


def euler_explorer(order: str = "ZYX", frame: str = "current", angles: ArrayLike = (0.5, 0.4, -0.3)) -> Explorer:
    """An explorer of Euler angles: three sliders turn a triad, with the gimbal axes and a gimbal-lock light.

    The sliders set the angles (α, β, γ) in [−π, π] of ``order`` and ``frame`` (as
    ``kinematics.euler_to_matrix``); the body triad shows R (its axes are R's columns, Eq. 3.48). Dashed: the
    three gimbal axes, the columns of :func:`euler_rate_map`; the light turns amber as σ_min of that map falls
    below 0.3, red below 0.05 (gimbal lock).

    Parameters
    ----------
    order : str, default "ZYX"
        The axes of the three rotations (one of ``kinematics.spatial.euler.ORDERS``).
    frame : {"current", "fixed"}, default "current"
        About the axes of the frame the earlier rotations made, or about the world axes.
    angles : array_like, shape (3,), default (0.5, 0.4, -0.3)
        The initial angles (α, β, γ) [rad], each in [−π, π].

    Returns
    -------
    Explorer
        Its ``info``: ``R`` (3, 3), ``E`` (the rate map), ``sigma`` (its singular values, largest first),
        ``sigma_min`` and ``gimbal_lock`` (σ_min < 0.05).

    Raises
    ------
    KinematicsError
        If ``order`` or ``frame`` is not one of its choices, or ``angles`` is not finite, of a wrong shape or
        outside [−π, π].
    """
    order = check_choice(order, "order", ORDERS)
    frame = check_choice(frame, "frame", ("current", "fixed"))
    start = check_array(angles, "angles", (3,), batch=False)

    def draw(ax: Any, alpha: float, beta: float, gamma: float) -> dict[str, Any]:
        R = euler_to_matrix([alpha, beta, gamma], order=order, frame=frame)
        E = euler_rate_map([alpha, beta, gamma], order, frame)
        sigma = np.linalg.svd(E, compute_uv=False)
        plot_transform(ax, np.eye(4), s=0.75, lw=1.0, alpha=0.35, gid="world")
        plot_transform(ax, R, s=1.0, labels=True, gid="body")
        for k, (name, colour) in enumerate(zip(("α", "β", "γ"), ("tab:purple", "tab:olive", "tab:cyan"), strict=True)):
            axis = E[:, k]
            ax.plot(*np.column_stack([-1.2 * axis, 1.2 * axis]), "--", color=colour, lw=1.2, gid=f"gimbal:{name}")
            ax.text(*(1.28 * axis), f"{name} axis", color=colour, fontsize=8)
        ax.set(xlim=(-1.2, 1.2), ylim=(-1.2, 1.2), zlim=(-1.2, 1.2), xlabel="x", ylabel="y", zlabel="z")
        ax.set_box_aspect((1, 1, 1))
        ax.set_title(f"{order} ({frame} frame): α={alpha:.2f}, β={beta:.2f}, γ={gamma:.2f} rad", fontsize=10)
        return {"R": R, "E": E, "sigma": sigma, "sigma_min": float(sigma[-1]),
                "gimbal_lock": bool(sigma[-1] < GIMBAL_RED)}

    def status(info: dict[str, Any]) -> tuple[str, str]:
        s = info["sigma_min"]
        light = "red" if s < GIMBAL_RED else "amber" if s < GIMBAL_AMBER else "green"
        words = {"red": "gimbal lock: two gimbal axes line up", "amber": "close to gimbal lock", "green": "no lock"}
        return light, f"σ_min of the angle-rate map = {s:.3f} — {words[light]}"

    span = (-np.pi, np.pi)
    controls = [Control(name, float(value), "float", *span, 0.01, label=f"{name} [rad]")
                for name, value in zip(("alpha", "beta", "gamma"), start, strict=True)]
    return Explorer(f"Euler angles {order}", controls, draw, (5.8, 5.4), 3, status)


# -- Denavit–Hartenberg --------------------------------------------------------------------------------------
def dh_explorer(a: float = 0.5, alpha: float = 0.8, d: float = 0.4, theta: float = 0.7) -> Explorer:
    """An explorer of one standard DH link: sliders for θ, d, a, α and the step redraw its construction.

    The figure is the four-step frame construction of chapter figure 3.21
    (:func:`~kinematics.plotting.plot_dh_construction`), drawn up to the step (0–4) of the last slider.

    Parameters
    ----------
    a : float, default 0.5
        Initial link length [m], in [0, 0.8].
    alpha : float, default 0.8
        Initial link twist [rad], in [−π, π].
    d : float, default 0.4
        Initial link offset [m], in [−0.5, 0.8].
    theta : float, default 0.7
        Initial joint angle [rad], in [−π, π].

    Returns
    -------
    Explorer
        Its ``info``: ``frames`` (the five frames of :func:`~kinematics.plotting.dh_steps`) and ``H``
        (frame {i} in {i−1}, Eq. 3.162).

    Raises
    ------
    KinematicsError
        If a parameter is not a finite number in its range.
    """

    def draw(ax: Any, theta: float, d: float, a: float, alpha: float, step: int) -> dict[str, Any]:
        plot_dh_construction(ax, a=a, alpha=alpha, d=d, theta=theta, s=0.3, upto=step)
        ax.set(xlim=(-0.6, 0.9), ylim=(-0.75, 0.75), zlim=(-0.45, 1.05), xlabel="x [m]", ylabel="y [m]",
               zlabel="z [m]")
        ax.set_box_aspect((1, 1, 1))
        ax.view_init(elev=22, azim=-58)
        names = ("frame {i−1}", "1. turn θ about z", "2. slide d along z", "3. slide a along x", "4. turn α about x")
        ax.set_title(names[step], fontsize=10)
        frames = dh_steps(a, alpha, d, theta)
        return {"frames": frames, "H": frames[-1]}

    controls = [
        Control("theta", check_scalar(theta, "theta"), "float", -np.pi, np.pi, 0.01, label="θ [rad]"),
        Control("d", check_scalar(d, "d"), "float", -0.5, 0.8, 0.01, label="d [m]"),
        Control("a", check_scalar(a, "a"), "float", 0.0, 0.8, 0.01, label="a [m]"),
        Control("alpha", check_scalar(alpha, "alpha"), "float", -np.pi, np.pi, 0.01, label="α [rad]"),
        Control("step", 4, "int", 0, 4, 1, label="step"),
    ]
    return Explorer("DH construction", controls, draw, (5.8, 5.6), 3)


# -- planar 2R inverse kinematics ----------------------------------------------------------------------------
def ik_2r_explorer(l1: float = 0.5, l2: float = 0.5, target: ArrayLike = (0.6, 0.4), elbow: str = "up") -> Explorer:
    """An explorer of a planar 2R arm reaching a target you move, with an elbow up/down toggle.

    The arm follows the closed form of Eqs. 3.170–3.184 (``closed_form.planar_2r_ik``), over the workspace
    (the annulus ``|l1 − l2| ≤ r ≤ l1 + l2``, a disk when l1 = l2) and, when shown, the manipulability ellipse of
    the Jacobian's position rows (Eq. 3.212) at the hand, at a scale of 0.25 s: its semi-axes are the singular
    values. "up" is the solution with θ2 ≤ 0 (the elbow on the left of the line from the base to the target).
    Out of reach, the arm points at the target, stretched or folded, and the light is red; it is amber near a
    singularity (σ_min below 5 % of l1 + l2).

    Parameters
    ----------
    l1, l2 : float, default 0.5
        Link lengths [m], > 0.
    target : array_like, shape (2,), default (0.6, 0.4)
        Initial target (x, y) [m], each within ±1.1 (l1 + l2) (the sliders' range).
    elbow : {"up", "down"}, default "up"
        Initial elbow solution.

    Returns
    -------
    Explorer
        Its ``info``: ``q`` (θ1, θ2) [rad], ``reachable``, ``hand`` and ``elbow_point`` (x, y) [m], ``J``
        (2 × 2), ``sigma`` (its singular values, largest first) and ``manipulability`` (``|det J|``).

    Raises
    ------
    KinematicsError
        If a length is not a number > 0, ``target`` is not finite, of a wrong shape or out of the sliders'
        range, or ``elbow`` is not "up" or "down".
    """
    l1, l2 = check_scalar(l1, "l1", positive=True), check_scalar(l2, "l2", positive=True)
    x0, y0 = check_array(target, "target", (2,), batch=False)
    reach = l1 + l2

    def draw(ax: Any, x: float, y: float, elbow: str, ellipse: bool) -> dict[str, Any]:
        plot_annulus(ax, abs(l1 - l2), reach, color="tab:green", alpha=0.12, label="workspace")
        try:
            solutions = planar_2r_ik(l1, l2, x, y)
            reachable = True
        except UnreachableError:
            reachable = False
            phi = np.arctan2(y, x)
            solutions = [(phi, 0.0)] if np.hypot(x, y) > reach else [(phi if l1 >= l2 else phi + np.pi, np.pi)]
        wanted = [s for s in solutions if (s[1] <= 0.0 if elbow == "up" else s[1] >= 0.0)]
        t1, t2 = (wanted or solutions)[0]
        elbow_point = np.array([l1 * np.cos(t1), l1 * np.sin(t1)])
        hand = elbow_point + l2 * np.array([np.cos(t1 + t2), np.sin(t1 + t2)])
        plot_chain(ax, np.array([[0.0, 0.0], elbow_point, hand]), gid="arm", label="arm")
        ax.plot(x, y, "o" if reachable else "x", color="tab:red" if not reachable else "k", ms=10, mew=2,
                gid="target", label="target")
        J = planar_2r_jacobian(l1, l2, t1, t2)[:2]
        radii, _ = ellipse_axes(J)
        if ellipse:
            plot_ellipse(ax, J, hand, scale=0.25, color="tab:blue", gid="ellipse", label="velocity ellipse (×0.25 s)")
        lim = 1.15 * reach
        ax.set(xlim=(-lim, lim), ylim=(-lim, lim), xlabel="x [m]", ylabel="y [m]")
        ax.set_aspect("equal", adjustable="box")
        ax.legend(loc="lower left", fontsize=8)
        ax.set_title(f"θ1 = {t1:.3f}, θ2 = {t2:.3f} rad (elbow {elbow})", fontsize=10)
        return {"q": np.array([t1, t2]), "reachable": reachable, "hand": hand, "elbow_point": elbow_point, "J": J,
                "sigma": radii, "manipulability": float(abs(np.linalg.det(J)))}

    def status(info: dict[str, Any]) -> tuple[str, str]:
        if not info["reachable"]:
            return "red", "target out of reach: the arm points at it"
        s = info["sigma"]
        light = "amber" if s[-1] < 0.05 * reach else "green"
        return light, (f"σ = ({s[0]:.3f}, {s[1]:.3f}) m/rad, manipulability σ1σ2 = {info['manipulability']:.4f}"
                       + (" — near a singularity" if light == "amber" else ""))

    controls = [
        Control("x", float(x0), "float", -1.1 * reach, 1.1 * reach, 0.005, label="target x [m]"),
        Control("y", float(y0), "float", -1.1 * reach, 1.1 * reach, 0.005, label="target y [m]"),
        Control("elbow", check_choice(elbow, "elbow", ("up", "down")), "choice", options=("up", "down"),
                label="elbow"),
        Control("ellipse", True, "bool", label="manipulability ellipse"),
    ]
    return Explorer("2R inverse kinematics", controls, draw, (5.6, 5.4), 2, status)


# -- mobile robots -------------------------------------------------------------------------------------------
FIG_3_7_POSITIONS = ((-1.0, -1.0), (1.0, -1.0), (0.0, 1.0))
"""Wheel positions of the tricycles of Fig. 3.7 [m]."""
FIG_3_7A_Y_AXES = ((-1.0, -1.0), (-1.0, 1.0), (0.0, -1.0))
"""Their axle directions in Fig. 3.7a (the table before Eq. 3.25): one common centre, the origin."""


def icr_explorer(positions: ArrayLike = FIG_3_7_POSITIONS, y_axes: ArrayLike = FIG_3_7A_Y_AXES) -> Explorer:
    """An explorer of the instantaneous centre of rotation: one slider per wheel turns its axle.

    Slider i sets the axle direction y_i = (cos φ_i, sin φ_i) of wheel i, φ_i in [−π, π]; the figure
    (:func:`~kinematics.plotting.plot_icr`) draws the wheels, their axle lines and the centre they share, or
    the pairwise intersections when they are immobilised (chapter figures 3.6–3.7, Eqs. 3.19–3.24). The
    defaults are the tricycle of figure 3.7a; turn wheel 3 by 90° to get figure 3.7b.

    Parameters
    ----------
    positions : array_like, shape (n, 2), default ((-1, -1), (1, -1), (0, 1))
        Wheel contact points [m], n ≥ 2.
    y_axes : array_like, shape (n, 2), default ((-1, -1), (-1, 1), (0, -1))
        Initial axle directions (only their angles are used).

    Returns
    -------
    Explorer
        Its ``info``: ``y_axes`` (n, 2, unit vectors), and ``kind``, ``center``, ``residual`` and
        ``pairwise`` of :func:`~kinematics.plotting.wheel_layout`.

    Raises
    ------
    KinematicsError
        If ``positions`` or ``y_axes`` is not finite or of a wrong shape, or there are fewer than 2 wheels.
    """
    P = check_array(positions, "positions", (None, 2), batch=False)
    Y = check_array(y_axes, "y_axes", (len(P), 2), batch=False)
    if len(P) < 2:
        raise KinematicsError(f"positions must hold at least 2 wheels; got {len(P)}")
    angles = np.arctan2(Y[:, 1], Y[:, 0])

    def draw(ax: Any, **phis: float) -> dict[str, Any]:
        directions = np.array([[np.cos(phis[f"phi{i}"]), np.sin(phis[f"phi{i}"])] for i in range(1, len(P) + 1)])
        layout = wheel_layout(P, directions)
        plot_icr(ax, P, directions, gid="icr")
        return {"y_axes": directions, "kind": layout.kind, "center": layout.center, "residual": layout.residual,
                "pairwise": layout.pairwise}

    def status(info: dict[str, Any]) -> tuple[str, str]:
        light = {"centre": "green", "axle": "green", "translation": "amber", "immobilised": "red"}[info["kind"]]
        text = {"centre": f"centre at ({info['center'][0]:.3f}, {info['center'][1]:.3f}) m" if info["center"] is not
                None else "", "axle": "all wheels on one axle line", "translation": "straight line only",
                "immobilised": f"immobilised, |A t − b| = {np.linalg.norm(info['residual']):.3f} m"}[info["kind"]]
        return light, text

    controls = [Control(f"phi{i}", float(a), "float", -np.pi, np.pi, 0.01, label=f"axle of wheel {i}, φ{i} [rad]")
                for i, a in enumerate(angles, start=1)]
    return Explorer("instantaneous centre of rotation", controls, draw, (5.6, 5.6), 2, status)


def differential_drive_explorer(b: float = 0.4, v_l: float = 0.6, v_r: float = 1.0) -> Explorer:
    """An explorer of a differential drive: sliders for the wheel speeds draw the arcs and their centre.

    The sliders set v_ℓ and v_r in [−1, 1] m/s and the time shown, 0.1–10 s; the figure
    (:func:`~kinematics.plotting.plot_differential_drive`, chapter figure 3.8a) draws the arc of the body and of
    each wheel from the pose (0, 0, 0) and the common centre on the axle line.

    Parameters
    ----------
    b : float, default 0.4
        Track width [m], > 0.
    v_l, v_r : float
        Initial wheel speeds [m/s], in [−1, 1]; default 0.6 and 1.0.

    Returns
    -------
    Explorer
        Its ``info``: ``v`` [m/s] and ``omega`` [rad/s] (Eqs. 3.35, 3.40), ``r`` (v/ω [m], inf when ω = 0),
        ``kappa`` (Eq. 3.41) and ``center`` ((0, r) [m], None when ω = 0).

    Raises
    ------
    KinematicsError
        If ``b`` is not a number > 0, or a speed is not a finite number in [−1, 1].
    """
    drive = DifferentialDrive(b)

    def draw(ax: Any, v_l: float, v_r: float, duration: float) -> dict[str, Any]:
        plot_differential_drive(ax, drive.b, v_l, v_r, duration=duration, gid="diffdrive")
        v, omega = (float(x) for x in drive.forward(v_l, v_r))
        r = v / omega if omega != 0.0 else np.inf
        center = None if omega == 0.0 else np.array([0.0, r])
        return {"v": v, "omega": omega, "r": r, "kappa": float(drive.curvature(v_l, v_r)), "center": center}

    def status(info: dict[str, Any]) -> tuple[str, str]:
        if info["omega"] == 0.0:
            return "amber", f"v = {info['v']:.3f} m/s, ω = 0: a straight line (centre at infinity)"
        return "green", f"v = {info['v']:.3f} m/s, ω = {info['omega']:.3f} rad/s, r = v/ω = {info['r']:.3f} m"

    controls = [
        Control("v_l", check_scalar(v_l, "v_l"), "float", -1.0, 1.0, 0.01, label="v_ℓ [m/s]"),
        Control("v_r", check_scalar(v_r, "v_r"), "float", -1.0, 1.0, 0.01, label="v_r [m/s]"),
        Control("duration", 2.0, "float", 0.1, 10.0, 0.1, label="time shown [s]"),
    ]
    return Explorer("differential drive", controls, draw, (6.0, 5.4), 2, status)


def bicycle_explorer(b: float = 1.2, v: float = 1.0, alpha: float = 0.4) -> Explorer:
    """An explorer of a bicycle: sliders for the speed and steering angle draw the arc and its centre.

    The sliders set the rear-wheel speed v in [−2, 2] m/s, the steering angle α within ±80° (a real steering
    angle lies in (−π/2, π/2)) and the time shown, 0.1–15 s; the figure
    (:func:`~kinematics.plotting.plot_bicycle`, chapter figure 3.8b) draws both axle lines, the centre where
    they meet, the triangle b = h sin α, r = h cos α (Eqs. 3.44–3.45) and the arc, from the pose (0, 0, 0).

    Parameters
    ----------
    b : float, default 1.2
        Wheelbase [m], > 0.
    v : float, default 1.0
        Initial rear-wheel speed [m/s], in [−2, 2].
    alpha : float, default 0.4
        Initial steering angle [rad], within ±80° (±1.396 rad).

    Returns
    -------
    Explorer
        Its ``info``: ``omega`` [rad/s] (Eq. 3.46), ``r`` (b / tan α [m], inf when α = 0), ``h`` [m] and
        ``center`` ((0, r) [m], None when α = 0).

    Raises
    ------
    KinematicsError
        If ``b`` is not a number > 0, or ``v`` or ``alpha`` is not a finite number in its range.
    """
    bike = Bicycle(b)
    limit = np.radians(80.0)

    def draw(ax: Any, v: float, alpha: float, duration: float) -> dict[str, Any]:
        plot_bicycle(ax, bike.b, v, alpha, duration=duration, gid="bicycle")
        omega = float(bike.omega(v, alpha))
        r = bike.b / np.tan(alpha) if alpha != 0.0 else np.inf
        center = None if not np.isfinite(r) else np.array([0.0, r])
        return {"omega": omega, "r": r, "h": float(np.hypot(bike.b, r)) if np.isfinite(r) else np.inf,
                "center": center}

    def status(info: dict[str, Any]) -> tuple[str, str]:
        if info["center"] is None:
            return "amber", "α = 0: straight ahead (the axle lines are parallel)"
        return "green", f"ω = v tan α / b = {info['omega']:.3f} rad/s, r = {info['r']:.3f} m, h = {info['h']:.3f} m"

    controls = [
        Control("v", check_scalar(v, "v"), "float", -2.0, 2.0, 0.01, label="v [m/s]"),
        Control("alpha", check_scalar(alpha, "alpha"), "float", -limit, limit, 0.01, label="α [rad]"),
        Control("duration", 3.0, "float", 0.1, 15.0, 0.1, label="time shown [s]"),
    ]
    return Explorer("bicycle", controls, draw, (6.0, 5.4), 2, status)
