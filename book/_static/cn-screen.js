/* Control Notebooks: screen and accessibility fixes to the book theme
 * (sphinx-book-theme 1.3.0 on pydata-sphinx-theme 0.17.1). Loaded on every page
 * (Jupyter Book adds every .js of book/_static); see book/_ext/screen.py.
 *
 * 1. Sidebar toggles. pydata-sphinx-theme binds its "open the sidebar as a
 *    dialog" handler to the FIRST .primary-toggle / .secondary-toggle of the
 *    page, a hidden duplicate in its own header, so the visible buttons of
 *    sphinx-book-theme do nothing on a phone or a narrow window, and the book
 *    theme's "collapse the sidebar" fix is bound to that same hidden button
 *    (pydata/pydata-sphinx-theme#2451, executablebooks/sphinx-book-theme#988).
 *    Here ONE click handler, on the document in the capture phase (so it runs
 *    before, and instead of, the themes' handlers), serves every toggle:
 *    - narrow window (the sidebar is not shown beside the article): move the
 *      sidebar's content into the theme's <dialog> and open it (the theme's own
 *      dialog listeners close it on Escape or a backdrop click and move the
 *      content back); a click on a link inside closes it;
 *    - wide window: the navigation toggle collapses / restores the sidebar.
 *    Each toggle tells its state (aria-expanded) and what it controls.
 * 2. Wide display equations scroll sideways inside their own box; the box is
 *    focusable (keyboard scrolling) and marked so that CSS shows a hint.
 * 3. Search excerpts: the excerpt under a search result is cut from the page's
 *    HTML, where a formula is still TeX ("\(\alpha_D\)"); formulas are turned
 *    into readable text (α_D) first.
 */
(function () {
  "use strict";

  const onReady = (fn) =>
    document.readyState === "loading"
      ? document.addEventListener("DOMContentLoaded", fn)
      : fn();

  // ------------------------------------------------------------ 1. sidebars
  const SIDEBARS = {
    primary: {
      sidebar: "pst-primary-sidebar",
      dialog: "pst-primary-sidebar-modal",
      label: "Book navigation",
    },
    secondary: {
      sidebar: "pst-secondary-sidebar",
      dialog: "pst-secondary-sidebar-modal",
      label: "Contents of this page",
    },
  };

  const move = (from, to) => {
    Array.from(from.childNodes).forEach((node) => to.appendChild(node));
    Array.from(from.classList).forEach((cls) => {
      from.classList.remove(cls);
      to.classList.add(cls);
    });
  };

  // Is the navigation laid out beside the article (a wide window: the themes'
  // breakpoint, 992 px)? Then its toggle collapses it; otherwise (and for the
  // page contents, whose button only shows in narrow windows) the toggle opens
  // it as a dialog.
  const WIDE = "(min-width: 992px)";
  const besideArticle = () => window.matchMedia(WIDE).matches;

  const toggles = (which) =>
    document.querySelectorAll(which === "primary" ? ".primary-toggle" : ".secondary-toggle");

  const setExpanded = (which, open) =>
    toggles(which).forEach((b) => b.setAttribute("aria-expanded", String(open)));

  function openDialog(which, button) {
    const ids = SIDEBARS[which];
    const sidebar = document.getElementById(ids.sidebar);
    const dialog = document.getElementById(ids.dialog);
    if (!sidebar || !dialog || dialog.open) return;
    if (!dialog.dataset.cnReady) {
      dialog.dataset.cnReady = "1";
      dialog.setAttribute("aria-label", ids.label);
      // The theme moves the content back on "close"; its listener was added
      // first. Give the focus back to the button that opened the dialog.
      dialog.addEventListener("close", () => {
        // (the theme's listener has already moved it back when it has one)
        if (dialog.children.length > 0) move(dialog, sidebar);
        setExpanded(which, false);
        const back = dialog._cnOpener;
        dialog._cnOpener = null;
        if (back && back.focus) back.focus();
      });
      // A link chosen in the dialog: close it (a link to another page then
      // loads that page; a link to a section of this page scrolls there).
      dialog.addEventListener("click", (event) => {
        if (event.target.closest("a[href]")) dialog.close();
      });
    }
    dialog._cnOpener = button;
    move(sidebar, dialog);
    dialog.showModal();
    setExpanded(which, true);
  }

  function collapse(button) {
    const sidebar = document.getElementById(SIDEBARS.primary.sidebar);
    if (!sidebar) return;
    const hidden = sidebar.classList.toggle("pst-sidebar-hidden");
    setExpanded("primary", !hidden);
  }

  document.addEventListener(
    "click",
    (event) => {
      const button = event.target.closest && event.target.closest(".primary-toggle, .secondary-toggle");
      if (!button) return;
      event.preventDefault();
      event.stopImmediatePropagation();
      const which = button.classList.contains("primary-toggle") ? "primary" : "secondary";
      const sidebar = document.getElementById(SIDEBARS[which].sidebar);
      if (!sidebar) return;
      if (which === "primary" && besideArticle()) collapse(button);
      else openDialog(which, button);
      button.blur();
    },
    true,
  );

  onReady(() => {
    for (const which of ["primary", "secondary"]) {
      const sidebar = document.getElementById(SIDEBARS[which].sidebar);
      toggles(which).forEach((b) => {
        b.setAttribute("aria-controls", SIDEBARS[which].sidebar);
        b.setAttribute(
          "aria-expanded",
          String(
            !!sidebar &&
              which === "primary" &&
              besideArticle() &&
              !sidebar.classList.contains("pst-sidebar-hidden"),
          ),
        );
      });
    }
  });

  // ------------------------------------------ 2. wide equations scroll, with a hint
  // The theme lets a display equation's MathJax container (in div.math) scroll
  // sideways. An equation wider than the column: its div.math gets .cn-scrolls
  // (the CSS hint) and the container is focusable for keyboard scrolling (MathJax
  // usually makes it so already). The container's own name (the formula) stays.
  function markWideMath() {
    document.querySelectorAll("div.math").forEach((box) => {
      const scroller = box.querySelector("mjx-container") || box;
      const wide = scroller.scrollWidth > scroller.clientWidth + 1;
      box.classList.toggle("cn-scrolls", wide);
      if (wide && scroller.tabIndex < 0) scroller.tabIndex = 0;
    });
  }
  onReady(() => {
    const mj = window.MathJax;
    const typeset = mj && mj.startup && mj.startup.promise;
    (typeset ? typeset : Promise.resolve()).then(markWideMath, markWideMath);
    let pending = null;
    window.addEventListener("resize", () => {
      clearTimeout(pending);
      pending = setTimeout(markWideMath, 150);
    });
  });
  window.cnMarkWideMath = markWideMath;

  // ------------------------------------------------------ 3. search excerpts
  const TEX = {
    alpha: "α", beta: "β", gamma: "γ", delta: "δ", epsilon: "ε", varepsilon: "ε",
    zeta: "ζ", eta: "η", theta: "θ", vartheta: "ϑ", iota: "ι", kappa: "κ",
    lambda: "λ", mu: "μ", nu: "ν", xi: "ξ", pi: "π", rho: "ρ", sigma: "σ",
    tau: "τ", upsilon: "υ", phi: "φ", varphi: "φ", chi: "χ", psi: "ψ", omega: "ω",
    Gamma: "Γ", Delta: "Δ", Theta: "Θ", Lambda: "Λ", Xi: "Ξ", Pi: "Π",
    Sigma: "Σ", Phi: "Φ", Psi: "Ψ", Omega: "Ω",
    le: "≤", leq: "≤", ge: "≥", geq: "≥", ne: "≠", neq: "≠", approx: "≈",
    sim: "∼", to: "→", rightarrow: "→", infty: "∞", cdot: "·", times: "×",
    partial: "∂", nabla: "∇", in: "∈", sum: "Σ", int: "∫", pm: "±", dot: "",
    top: "ᵀ", prime: "′", ell: "ℓ", mid: "|", lVert: "‖", rVert: "‖", Vert: "‖",
  };
  const texToText = (tex) =>
    tex
      .replace(/^\s*(\\\(|\\\[|\$\$?)/, "")
      .replace(/(\\\)|\\\]|\$\$?)\s*$/, "")
      .replace(/\\(?:begin|end)\{[^}]*\}/g, " ")
      .replace(/\\(?:left|right|big|Big|bigg|Bigg|mathrm|mathbf|mathcal|operatorname|text|boldsymbol|quad|qquad|displaystyle)\b/g, " ")
      .replace(/\\([A-Za-z]+)/g, (m, name) => (name in TEX ? TEX[name] : name))
      .replace(/\\[,;:!]/g, " ")
      .replace(/\\\\/g, "; ")
      .replace(/[{}]/g, "")
      .replace(/&/g, " ")
      .replace(/\s+/g, " ")
      .trim();
  window.cnTexToText = texToText;

  const install = () => {
    // `Search` is sphinx's searchtools.js object (a global const on search.html).
    if (typeof Search === "undefined" || Search._cnPatched) return;
    const original = Search.htmlToText;
    Search.htmlToText = (htmlString, anchor) => {
      const doc = new DOMParser().parseFromString(htmlString, "text/html");
      doc.querySelectorAll("span.math, div.math").forEach((el) => {
        el.replaceWith(doc.createTextNode(" " + texToText(el.textContent) + " "));
      });
      return original(doc.documentElement.outerHTML, anchor);
    };
    Search._cnPatched = true;
  };
  install();
  onReady(install);
})();
