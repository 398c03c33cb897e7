#include "geo/gpkg_rtree.hpp"

#include "geo/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sqlite3.h>
#include <tbb/parallel_sort.h>

namespace macchia::geo {

namespace {
// SQLite's own rounding of a coordinate into the R*Tree's float32 cells
// (rtreeValueDown/Up): a box never shrinks below what it holds.
float roundDown(double d) {
  float f = float(d);
  if (f > d) f = float(d * (d < 0 ? 1.0 + 1.0 / 8388608.0 : 1.0 - 1.0 / 8388608.0));
  return f;
}
float roundUp(double d) {
  float f = float(d);
  if (f < d) f = float(d * (d < 0 ? 1.0 - 1.0 / 8388608.0 : 1.0 + 1.0 / 8388608.0));
  return f;
}

// A cell of a node: a box and what it points to (a fid in a leaf, a node below).
struct Cell {
  float x0, x1, y0, y1;
  std::uint32_t child;
};

std::string quoted(const std::string& id) {
  std::string out = "\"";
  for (char c : id)
    out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

class Db {
public:
  Db(const std::string& path)
      : path_(path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK)
      fail("cannot open it to index it");
  }
  ~Db() {
    if (db_) sqlite3_close(db_);
  }
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;
  [[noreturn]] void fail(const std::string& what) const {
    std::string why = what;
    if (db_) {
      why += std::string(": ") + sqlite3_errmsg(db_);
      // SQLite's "disk I/O error" hides the OS's reason (a full disk, a file
      // too large): name it.
      if (const int e = sqlite3_system_errno(db_); e != 0)
        why += std::string(" (") + std::strerror(e) + ")";
    }
    throw OutputError("output: cannot write " + path_ + " (" + why + ")");
  }
  void exec(const std::string& sql) {
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK)
      fail("SQL failed: " + sql.substr(0, 60));
  }
  sqlite3_stmt* prepare(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr) != SQLITE_OK)
      fail("SQL failed: " + sql.substr(0, 60));
    stmts_.push_back(s);
    return s;
  }
  void step(sqlite3_stmt* s) {
    const int rc = sqlite3_step(s);
    if (rc != SQLITE_DONE && rc != SQLITE_ROW) fail("SQL step failed");
    sqlite3_reset(s);
  }
  // The first row's integer columns of a query.
  std::vector<std::int64_t> row(const std::string& sql, int columns) {
    sqlite3_stmt* s = prepare(sql);
    if (sqlite3_step(s) != SQLITE_ROW) fail("no row from " + sql.substr(0, 60));
    std::vector<std::int64_t> out;
    for (int c = 0; c < columns; ++c)
      out.push_back(sqlite3_column_int64(s, c));
    sqlite3_reset(s);
    return out;
  }
  void close() {
    for (sqlite3_stmt* s : stmts_)
      sqlite3_finalize(s);
    stmts_.clear();
    if (sqlite3_close(db_) != SQLITE_OK) fail("cannot close it");
    db_ = nullptr;
  }

private:
  std::string path_;
  sqlite3* db_ = nullptr;
  std::vector<sqlite3_stmt*> stmts_;
};

// A node's blob as SQLite's R*Tree stores it, big endian: u16 depth (the
// root's only), u16 cell count, then per cell i64 rowid and 4 float32
// (minx, maxx, miny, maxy), zero padded to the tree's node size.
class NodeBlob {
public:
  explicit NodeBlob(std::size_t bytes)
      : bytes_(bytes, 0) {}
  void fill(int depth, const Cell* cells, std::size_t n) {
    std::fill(bytes_.begin(), bytes_.end(), 0);
    put(0, std::uint64_t(depth), 2);
    put(2, n, 2);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t at = 4 + 24 * i;
      put(at, cells[i].child, 8);
      const float v[4] = {cells[i].x0, cells[i].x1, cells[i].y0, cells[i].y1};
      for (int k = 0; k < 4; ++k) {
        std::uint32_t bits;
        std::memcpy(&bits, &v[k], 4);
        put(at + 8 + 4 * k, bits, 4);
      }
    }
  }
  const void* data() const { return bytes_.data(); }
  int size() const { return int(bytes_.size()); }

private:
  void put(std::size_t at, std::uint64_t v, int n) {
    for (int i = n - 1; i >= 0; --i, v >>= 8)
      bytes_[at + std::size_t(i)] = std::uint8_t(v & 0xFF);
  }
  std::vector<std::uint8_t> bytes_;
};

// Sort-tile-recursive order of one level: slices by x, then y inside each;
// every comparison falls back to the child, so the order is one on any thread count.
void strOrder(std::vector<Cell>& cells, std::size_t perNode) {
  auto cx = [](const Cell& c) { return double(c.x0) + double(c.x1); };
  auto cy = [](const Cell& c) { return double(c.y0) + double(c.y1); };
  tbb::parallel_sort(cells.begin(), cells.end(), [&](const Cell& a, const Cell& b) {
    if (cx(a) != cx(b)) return cx(a) < cx(b);
    if (cy(a) != cy(b)) return cy(a) < cy(b);
    return a.child < b.child;
  });
  const std::size_t nodes = (cells.size() + perNode - 1) / perNode;
  const auto slices = std::size_t(std::ceil(std::sqrt(double(nodes))));
  const std::size_t slice = slices * perNode;
  for (std::size_t s = 0; s < cells.size(); s += slice)
    std::sort(cells.begin() + std::ptrdiff_t(s),
              cells.begin() + std::ptrdiff_t(std::min(cells.size(), s + slice)),
              [&](const Cell& a, const Cell& b) {
                if (cy(a) != cy(b)) return cy(a) < cy(b);
                if (cx(a) != cx(b)) return cx(a) < cx(b);
                return a.child < b.child;
              });
}
} // namespace

void addPointRtree(const std::string& path, const RtreeTarget& t,
                   const std::vector<LonLat>& points) {
  if (points.size() >= std::size_t(UINT32_MAX))
    throw OutputError("output: cannot index " + path + " (" + std::to_string(points.size()) +
                      " points; at most 4294967294)");
  const std::string rtree = "rtree_" + t.table + "_" + t.geom;
  Db db(path);
  db.exec("BEGIN");
  const auto stored = db.row("SELECT count(*), coalesce(min(" + quoted(t.fid) + "), 1), " +
                                 "coalesce(max(" + quoted(t.fid) + "), 0) FROM " + quoted(t.table),
                             3);
  if (stored[0] != std::int64_t(points.size()) || stored[1] != 1 ||
      stored[2] != std::int64_t(points.size()))
    db.fail("its layer's fids are not 1.." + std::to_string(points.size()));
  db.exec("CREATE VIRTUAL TABLE " + quoted(rtree) + " USING rtree(id, minx, maxx, miny, maxy)");
  // SQLite chose the node size from the page size when it made the empty root.
  const auto nodeBytes = std::size_t(
      db.row("SELECT length(data) FROM " + quoted(rtree + "_node") + " WHERE nodeno = 1", 1)[0]);
  const std::size_t perNode = (nodeBytes - 4) / 24;
  if (perNode < 4) db.fail("unexpected R*Tree node size " + std::to_string(nodeBytes));

  std::vector<Cell> cells(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    cells[i] = {roundDown(points[i].lon), roundUp(points[i].lon), roundDown(points[i].lat),
                roundUp(points[i].lat), std::uint32_t(i + 1)};
  sqlite3_stmt* addNode =
      db.prepare("INSERT INTO " + quoted(rtree + "_node") + " (nodeno, data) VALUES (?, ?)");
  sqlite3_stmt* setRoot =
      db.prepare("UPDATE " + quoted(rtree + "_node") + " SET data = ? WHERE nodeno = 1");
  NodeBlob blob(nodeBytes);
  // Which node holds each fid and each node's parent, inserted in key order at the end.
  std::vector<std::uint32_t> leafOf(points.size() + 1, 1), parentOf(2, 0);
  int depth = 0;
  std::uint32_t next = 2;
  while (cells.size() > perNode) {
    strOrder(cells, perNode);
    std::vector<Cell> above;
    above.reserve(cells.size() / perNode + 1);
    for (std::size_t i = 0; i < cells.size(); i += perNode) {
      const std::size_t n = std::min(perNode, cells.size() - i);
      const std::uint32_t node = next++;
      Cell box{cells[i].x0, cells[i].x1, cells[i].y0, cells[i].y1, node};
      for (std::size_t k = i; k < i + n; ++k) {
        box.x0 = std::min(box.x0, cells[k].x0), box.x1 = std::max(box.x1, cells[k].x1);
        box.y0 = std::min(box.y0, cells[k].y0), box.y1 = std::max(box.y1, cells[k].y1);
        (depth == 0 ? leafOf : parentOf)[cells[k].child] = node;
      }
      blob.fill(0, &cells[i], n);
      sqlite3_bind_int64(addNode, 1, node);
      sqlite3_bind_blob(addNode, 2, blob.data(), blob.size(), SQLITE_STATIC);
      db.step(addNode);
      above.push_back(box);
    }
    parentOf.resize(next, 1); // the next level's nodes have no parent yet: the root's, if last
    cells = std::move(above);
    ++depth;
  }
  for (const Cell& c : cells)
    (depth == 0 ? leafOf : parentOf)[c.child] = 1;
  blob.fill(depth, cells.data(), cells.size());
  sqlite3_bind_blob(setRoot, 1, blob.data(), blob.size(), SQLITE_STATIC);
  db.step(setRoot);

  sqlite3_stmt* addRowid =
      db.prepare("INSERT INTO " + quoted(rtree + "_rowid") + " (rowid, nodeno) VALUES (?, ?)");
  for (std::size_t fid = 1; fid <= points.size(); ++fid) {
    sqlite3_bind_int64(addRowid, 1, std::int64_t(fid));
    sqlite3_bind_int64(addRowid, 2, leafOf[fid]);
    db.step(addRowid);
  }
  sqlite3_stmt* addParent = db.prepare("INSERT INTO " + quoted(rtree + "_parent") +
                                       " (nodeno, parentnode) VALUES (?, ?)");
  for (std::uint32_t node = 2; node < next; ++node) {
    sqlite3_bind_int64(addParent, 1, node);
    sqlite3_bind_int64(addParent, 2, parentOf[node]);
    db.step(addParent);
  }

  // The triggers that keep the index in step with edits, as GDAL writes them.
  const std::string T = quoted(t.table), G = quoted(t.geom), F = quoted(t.fid), R = quoted(rtree);
  const std::string box = "VALUES (NEW." + F + ",ST_MinX(NEW." + G + "), ST_MaxX(NEW." + G +
                          "),ST_MinY(NEW." + G + "), ST_MaxY(NEW." + G + "))";
  auto trigger = [&](const std::string& suffix, const std::string& body) {
    db.exec("CREATE TRIGGER " + quoted(rtree + "_" + suffix) + " " + body);
  };
  trigger("insert", "AFTER INSERT ON " + T + " WHEN (new." + G +
                        " NOT NULL AND NOT ST_IsEmpty(NEW." + G +
                        ")) BEGIN INSERT OR REPLACE INTO " + R + " " + box + "; END");
  trigger("update1", "AFTER UPDATE OF " + G + " ON " + T + " WHEN OLD." + F + " = NEW." + F +
                         " AND (NEW." + G + " NOTNULL AND NOT ST_IsEmpty(NEW." + G +
                         ")) BEGIN INSERT OR REPLACE INTO " + R + " " + box + "; END");
  trigger("update2", "AFTER UPDATE OF " + G + " ON " + T + " WHEN OLD." + F + " = NEW." + F +
                         " AND (NEW." + G + " ISNULL OR ST_IsEmpty(NEW." + G +
                         ")) BEGIN DELETE FROM " + R + " WHERE id = OLD." + F + "; END");
  trigger("update3", "AFTER UPDATE ON " + T + " WHEN OLD." + F + " != NEW." + F + " AND (NEW." + G +
                         " NOTNULL AND NOT ST_IsEmpty(NEW." + G + ")) BEGIN DELETE FROM " + R +
                         " WHERE id = OLD." + F + "; INSERT OR REPLACE INTO " + R + " " + box +
                         "; END");
  trigger("update4", "AFTER UPDATE ON " + T + " WHEN OLD." + F + " != NEW." + F + " AND (NEW." + G +
                         " ISNULL OR ST_IsEmpty(NEW." + G + ")) BEGIN DELETE FROM " + R +
                         " WHERE id IN (OLD." + F + ", NEW." + F + "); END");
  trigger("delete", "AFTER DELETE ON " + T + " WHEN old." + G + " NOT NULL BEGIN DELETE FROM " + R +
                        " WHERE id = OLD." + F + "; END");
  // The GeoPackage 1.2 table, when GDAL wrote no extension before.
  db.exec("CREATE TABLE IF NOT EXISTS gpkg_extensions (table_name TEXT, column_name TEXT, "
          "extension_name TEXT NOT NULL, definition TEXT NOT NULL, scope TEXT NOT NULL, "
          "CONSTRAINT ge_tce UNIQUE (table_name, column_name, extension_name))");
  sqlite3_stmt* ext = db.prepare(
      "INSERT INTO gpkg_extensions (table_name, column_name, extension_name, definition, scope) "
      "VALUES (?, ?, 'gpkg_rtree_index', 'http://www.geopackage.org/spec120/#extension_rtree', "
      "'write-only')");
  sqlite3_bind_text(ext, 1, t.table.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(ext, 2, t.geom.c_str(), -1, SQLITE_TRANSIENT);
  db.step(ext);
  db.exec("COMMIT");
  db.close();
}

} // namespace macchia::geo
