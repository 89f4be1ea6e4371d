// Run by book/_ext/pdf_book.py in the single-page book once MathJax is done: reshapes
// the page for paper (see that file's docstring). One arrow function, given
// {parts, title, subtitle, meta, frames, width, placeholder}; returns what it did.
(cfg) => {
  const done = {animations: [], explorers: 0, scaled_math: 0, scaled_tables: 0,
                dropdowns: 0, chapters: []};
  const article = document.querySelector("article.bd-article") || document.querySelector("main");
  if (!article) throw new Error("no article element in the single-page build");
  const book = document.createElement("div");
  book.className = "cn-book";

  // the "#" links after every heading are for the screen; in the tagged PDF they
  // would enter the bookmarks' titles
  document.querySelectorAll("a.headerlink").forEach((a) => a.remove());

  // ---- title page and table of contents
  const title = document.createElement("section");
  title.className = "cn-titlepage";
  title.innerHTML = `<div class="cn-title"></div><div class="cn-subtitle"></div>
    <div class="cn-meta"></div>`;
  title.querySelector(".cn-title").textContent = cfg.title;
  title.querySelector(".cn-subtitle").textContent = cfg.subtitle;
  title.querySelector(".cn-meta").innerHTML = cfg.meta.map(
    (line) => `<div>${line.replace(/&/g, "&amp;").replace(/</g, "&lt;")}</div>`).join("");
  book.appendChild(title);
  const toc = document.createElement("section");
  toc.className = "cn-toc";
  toc.innerHTML = "<h1>Contents</h1>";
  book.appendChild(toc);

  // ---- the root document (the introduction) keeps its place, retitled
  const intro = article.querySelector("section");
  const introHeading = intro && intro.querySelector("h1");
  if (introHeading) {
    introHeading.textContent = "About this book";
    intro.classList.add("cn-chapter", "cn-front");
    intro.id = intro.id || "about-this-book";
    done.chapters.push({doc: "intro", number: "", title: "About this book", id: intro.id});
  }
  const tocList = document.createElement("ol");
  const addEntry = (number, text, id) => {
    const li = document.createElement("li");
    li.innerHTML = `<span class="cn-toc-num"></span><span class="cn-toc-title"></span>
      <span class="cn-toc-dots"></span><span class="cn-page"></span>`;
    li.querySelector(".cn-toc-num").textContent = number;
    li.querySelector(".cn-toc-title").textContent = text;
    const page = li.querySelector(".cn-page");
    page.textContent = cfg.placeholder;
    page.dataset.target = id;
    tocList.appendChild(li);
  };
  if (introHeading) addEntry("", "About this book", intro.id);
  toc.appendChild(tocList);

  // ---- parts and chapters
  let chapterNumber = 0;
  const roman = ["I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X", "XI", "XII"];
  cfg.parts.forEach((part, k) => {
    const partHead = document.createElement("div");
    partHead.className = "cn-toc-part";
    partHead.textContent = part.numbered ? `Part ${roman[k] || k + 1} · ${part.caption}`
                                         : part.caption;
    const list = document.createElement("ol");
    toc.appendChild(partHead);
    toc.appendChild(list);
    let divider = null;
    part.docs.forEach((doc, j) => {
      const anchor = document.getElementById("document-" + doc);
      if (!anchor) throw new Error("document " + doc + " is missing from the single page");
      let section = anchor.nextElementSibling;
      while (section && section.tagName !== "SECTION") section = section.nextElementSibling;
      if (!section) throw new Error("no section after document-" + doc);
      const heading = section.querySelector("h1, h2");
      if (!heading) throw new Error("no title in document " + doc);
      // Sphinx numbers the chapters in the single page ("1. "): the print labels them
      // "Chapter 1" instead, and the two numberings must agree.
      const secnum = heading.querySelector(".section-number");
      const sphinxNumber = secnum ? secnum.textContent.trim().replace(/\.$/, "") : "";
      if (secnum) secnum.remove();
      heading.querySelectorAll(".headerlink").forEach((a) => a.remove());
      const text = heading.textContent.trim();
      section.classList.add("cn-chapter");
      if (!section.id) section.id = "cn-" + doc.replace(/[^a-z0-9]+/gi, "-");
      let number = "";
      if (part.numbered) {
        chapterNumber += 1;
        number = String(chapterNumber);
        if (sphinxNumber && sphinxNumber !== number) {
          throw new Error(`chapter ${doc}: the book numbers it ${sphinxNumber}, the print ${number}`);
        }
        const num = document.createElement("span");
        num.className = "cn-chapnum";
        num.textContent = "Chapter " + number;
        heading.prepend(num);
      }
      if (j === 0 && part.numbered) {
        divider = document.createElement("div");
        divider.className = "cn-part";
        divider.innerHTML = `<h1><span class="cn-part-label"></span><span></span></h1>`;
        divider.querySelector(".cn-part-label").textContent = `Part ${roman[k] || k + 1}`;
        divider.querySelector("h1 > span:last-child").textContent = part.caption;
        anchor.parentNode.insertBefore(divider, anchor);
      }
      const li = document.createElement("li");
      li.innerHTML = `<span class="cn-toc-num"></span><span class="cn-toc-title"></span>
        <span class="cn-toc-dots"></span><span class="cn-page"></span>`;
      li.querySelector(".cn-toc-num").textContent = number;
      li.querySelector(".cn-toc-title").textContent = text;
      const page = li.querySelector(".cn-page");
      page.textContent = cfg.placeholder;
      page.dataset.target = section.id;
      list.appendChild(li);
      done.chapters.push({doc, number, title: text, id: section.id, part: part.caption});
    });
  });

  // ---- animations: a few chosen frames and a note
  document.querySelectorAll("div.animation").forEach((div) => {
    const img = div.querySelector("img[id^='_anim_img']");
    const id = img ? img.id.replace("_anim_img", "") : null;
    const player = id ? window["anim" + id] : null;
    if (!player || !player.frames || !player.frames.length) {
      throw new Error("an animation without its player object (id " + id + ")");
    }
    const n = player.frames.length;
    const k = Math.min(cfg.frames, n);
    const picks = [];
    for (let i = 0; i < k; i++) picks.push(k === 1 ? 0 : Math.round(i * (n - 1) / (k - 1)));
    const grid = document.createElement("div");
    grid.className = "cn-print-frames";
    const fps = player.interval ? 1000 / player.interval : null;
    picks.forEach((i) => {
      const fig = document.createElement("figure");
      const frame = document.createElement("img");
      frame.src = player.frames[i].src;
      frame.alt = (img.alt ? img.alt + " " : "") + `Frame ${i + 1} of ${n}.`;
      const cap = document.createElement("figcaption");
      cap.textContent = `frame ${i + 1} of ${n}` +
        (fps ? ` (t = ${(i / fps).toFixed(2)} s of playback)` : "");
      fig.append(frame, cap);
      grid.appendChild(fig);
    });
    const note = document.createElement("div");
    note.className = "cn-print-note";
    note.textContent = `Animation: ${n} frames` + (fps ? `, played at ${fps.toFixed(1)} frames/s` : "") +
      ` in the HTML book. Printed here: ${k} of them (the first, the last, and evenly spaced).`;
    grid.appendChild(note);
    div.replaceWith(grid);
    done.animations.push({frames: n, shown: picks.map((i) => i + 1)});
  });

  // ---- explorers: the frame they open with, and a note
  document.querySelectorAll("figure.cn-explorer").forEach((fig) => {
    const slider = fig.querySelector("input[type='range']");
    const label = fig.querySelector(".cn-explorer-control label");
    const n = slider ? Number(slider.max) + 1 : 0;
    const note = document.createElement("div");
    note.className = "cn-print-note";
    note.textContent = `Explorer: in the HTML book a slider moves ` +
      `${label ? label.textContent.trim() : "the parameter"} over ${n} values; ` +
      `printed here at the value it opens with.`;
    fig.appendChild(note);
    done.explorers += 1;
  });

  // ---- solutions behind a toggle: open
  document.querySelectorAll(".toggle-hidden").forEach((el) => el.classList.remove("toggle-hidden"));
  document.querySelectorAll("details").forEach((el) => { el.open = true; done.dropdowns += 1; });
  done.dropdowns += document.querySelectorAll("div.dropdown").length;

  // ---- the book replaces the page (the theme's navigation goes)
  while (article.firstChild) book.appendChild(article.firstChild);
  document.body.replaceChildren(book);
  document.body.className = "cn-print";
  document.documentElement.className = "";

  // ---- what is still wider than the text: formulas and tables, scaled to fit
  book.style.width = cfg.width + "px";
  // read every width first, then write: one layout per round, not one per element
  const fitAll = (els, counter) => {
    for (let round = 0; round < 4; round++) {
      const wide = els.map((el) => [el, el.parentElement.clientWidth, el.scrollWidth])
        .filter(([, avail, need]) => avail && need > avail + 0.5);
      if (!wide.length) return;
      if (round === 0) done[counter] = wide.length;
      const sizes = wide.map(([el]) => parseFloat(getComputedStyle(el).fontSize));
      wide.forEach(([el, avail, need], i) => {
        el.style.fontSize = (sizes[i] * avail / need * 0.98) + "px";
      });
    }
  };
  fitAll([...book.querySelectorAll("mjx-container[display='true']")], "scaled_math");
  fitAll([...book.querySelectorAll("table")], "scaled_tables");
  book.style.width = "";
  done.images = book.querySelectorAll("img").length;
  done.overflowing = [...book.querySelectorAll("mjx-container[display='true'], table, pre, img")]
    .filter((el) => el.getBoundingClientRect().width > cfg.width + 1).length;
  return done;
}
