/* VTU/PVD, JSON and directories.  See output.h. */
#include <stenofsi/output.h>

#include <errno.h>
#include <stdint.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

PetscErrorCode FsiMakeDirectory(const char *dir)
{
  char path[PETSC_MAX_PATH_LEN];

  PetscFunctionBeginUser;
  PetscCall(PetscStrncpy(path, dir, sizeof path));
  for (char *p = path + 1; *p; p++) {
    if (*p != '/') continue;
    *p = 0;
    if (mkdir(path, 0775) && errno != EEXIST) SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot create directory %s: %s", path, strerror(errno));
    *p = '/';
  }
  if (mkdir(path, 0775) && errno != EEXIST) SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot create output directory %s: %s", path, strerror(errno));
  PetscCheck(access(path, W_OK | X_OK) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "output directory %s cannot be written: %s", path, strerror(errno));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiCheckOutputDirectory(const char *dir)
{
  char        path[PETSC_MAX_PATH_LEN];
  struct stat sb;

  PetscFunctionBeginUser;
  PetscCall(PetscStrncpy(path, dir, sizeof path));
  /* the directory itself, or the nearest ancestor that exists, must be a writable directory */
  for (;;) {
    if (stat(path, &sb) == 0) {
      PetscCheck(S_ISDIR(sb.st_mode), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "output directory %s cannot be created: %s is not a directory", dir, path);
      PetscCheck(access(path, W_OK | X_OK) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "output directory %s cannot be written: %s: %s", dir, path, strerror(errno));
      break;
    }
    PetscCheck(errno == ENOENT, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "output directory %s cannot be created: %s: %s", dir, path, strerror(errno));
    char *slash = strrchr(path, '/');
    if (!slash) break; /* a relative path: the working directory is checked by the write */
    if (slash == path) slash[1] = 0;
    else *slash = 0;
    if (!strcmp(path, "/")) break;
  }
  PetscFunctionReturn(0);
}

/* ---------- base64 ---------- */
typedef struct {
  FILE         *f;
  unsigned char buf[3];
  int           n;
} B64;

static void B64Flush(B64 *b, int final)
{
  static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  if (b->n == 0) return;
  if (b->n < 3 && !final) return;
  unsigned char c[3] = {b->buf[0], b->n > 1 ? b->buf[1] : 0, b->n > 2 ? b->buf[2] : 0};
  char          out[4];
  out[0] = tab[c[0] >> 2];
  out[1] = tab[((c[0] & 3) << 4) | (c[1] >> 4)];
  out[2] = b->n > 1 ? tab[((c[1] & 15) << 2) | (c[2] >> 6)] : '=';
  out[3] = b->n > 2 ? tab[c[2] & 63] : '=';
  fwrite(out, 1, 4, b->f);
  b->n = 0;
}

static void B64Write(B64 *b, const void *data, size_t len)
{
  const unsigned char *p = (const unsigned char *)data;
  for (size_t i = 0; i < len; i++) {
    b->buf[b->n++] = p[i];
    if (b->n == 3) B64Flush(b, 0);
  }
}

/* An inline binary DataArray: base64 of (UInt64 byte count, data), encoded as one stream. */
static void WriteArray(FILE *f, const char *type, const char *name, PetscInt ncomp, const void *data, size_t bytes)
{
  fprintf(f, "        <DataArray type=\"%s\"%s%s%s NumberOfComponents=\"%d\" format=\"binary\">\n          ", type, name ? " Name=\"" : "", name ? name : "", name ? "\"" : "", (int)ncomp);
  B64      b   = {f, {0, 0, 0}, 0};
  uint64_t len = (uint64_t)bytes;
  B64Write(&b, &len, sizeof len);
  B64Write(&b, data, bytes);
  B64Flush(&b, 1);
  fprintf(f, "\n        </DataArray>\n");
}

PetscErrorCode FsiVtuWrite(const char *path, FsiMesh mesh, PetscInt ncells, const PetscInt *cells, PetscInt nfields, const FsiVtuField *fields, PetscInt ncell_fields, const FsiVtuField *cell_fields)
{
  FILE    *f;
  PetscInt nc = cells ? ncells : mesh->ncells, npts = 0;
  PetscInt *node_map;
  char      tmp[PETSC_MAX_PATH_LEN + 8];

  PetscFunctionBeginUser;
  /* the points used by the selected cells */
  PetscCall(PetscMalloc1(mesh->nnodes, &node_map));
  for (PetscInt n = 0; n < mesh->nnodes; n++) node_map[n] = -1;
  for (PetscInt k = 0; k < nc; k++) {
    PetscInt c = cells ? cells[k] : k;
    for (PetscInt a = 0; a < 6; a++)
      if (node_map[mesh->cells[6 * c + a]] < 0) node_map[mesh->cells[6 * c + a]] = npts++;
  }
  PetscInt *pts;
  PetscCall(PetscMalloc1(npts, &pts));
  for (PetscInt n = 0; n < mesh->nnodes; n++)
    if (node_map[n] >= 0) pts[node_map[n]] = n;

  PetscCall(PetscSNPrintf(tmp, sizeof tmp, "%s.tmp", path));
  f = fopen(tmp, "w");
  PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s: %s", tmp, strerror(errno));
  fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n");
  fprintf(f, "    <Piece NumberOfPoints=\"%d\" NumberOfCells=\"%d\">\n      <Points>\n", (int)npts, (int)nc);
  double *buf;
  PetscCall(PetscMalloc1(3 * PetscMax(npts, nc) + 1, &buf));
  for (PetscInt i = 0; i < npts; i++) {
    buf[3 * i]     = mesh->x[2 * pts[i]];
    buf[3 * i + 1] = mesh->x[2 * pts[i] + 1];
    buf[3 * i + 2] = 0;
  }
  WriteArray(f, "Float64", "Points", 3, buf, sizeof(double) * 3 * npts);
  fprintf(f, "      </Points>\n      <Cells>\n");
  {
    int64_t *conn, *off;
    uint8_t *types;
    PetscCall(PetscMalloc1(6 * nc + 1, &conn));
    PetscCall(PetscMalloc1(nc + 1, &off));
    PetscCall(PetscMalloc1(nc + 1, &types));
    for (PetscInt k = 0; k < nc; k++) {
      PetscInt c = cells ? cells[k] : k;
      for (PetscInt a = 0; a < 6; a++) conn[6 * k + a] = node_map[mesh->cells[6 * c + a]]; /* gmsh T6 order = VTK_QUADRATIC_TRIANGLE */
      off[k]   = 6 * (k + 1);
      types[k] = 22;
    }
    WriteArray(f, "Int64", "connectivity", 1, conn, sizeof(int64_t) * 6 * nc);
    WriteArray(f, "Int64", "offsets", 1, off, sizeof(int64_t) * nc);
    WriteArray(f, "UInt8", "types", 1, types, nc);
    PetscCall(PetscFree(conn));
    PetscCall(PetscFree(off));
    PetscCall(PetscFree(types));
  }
  fprintf(f, "      </Cells>\n      <PointData>\n");
  for (PetscInt k = 0; k < nfields; k++) {
    PetscInt nout = fields[k].ncomp == 2 ? 3 : 1;
    for (PetscInt i = 0; i < npts; i++) {
      if (fields[k].ncomp == 2) {
        buf[3 * i]     = fields[k].values[2 * pts[i]];
        buf[3 * i + 1] = fields[k].values[2 * pts[i] + 1];
        buf[3 * i + 2] = 0;
      } else buf[i] = fields[k].values[pts[i]];
    }
    WriteArray(f, "Float64", fields[k].name, nout, buf, sizeof(double) * nout * npts);
  }
  fprintf(f, "      </PointData>\n      <CellData>\n");
  {
    int32_t *reg;
    PetscCall(PetscMalloc1(nc + 1, &reg));
    for (PetscInt k = 0; k < nc; k++) reg[k] = (int32_t)mesh->cell_region[cells ? cells[k] : k];
    WriteArray(f, "Int32", "region", 1, reg, sizeof(int32_t) * nc);
    PetscCall(PetscFree(reg));
  }
  for (PetscInt k = 0; k < ncell_fields; k++) {
    for (PetscInt i = 0; i < nc; i++) buf[i] = cell_fields[k].values[cells ? cells[i] : i];
    WriteArray(f, "Float64", cell_fields[k].name, 1, buf, sizeof(double) * nc);
  }
  fprintf(f, "      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
  PetscCall(PetscFree(buf));
  PetscCall(PetscFree(pts));
  PetscCall(PetscFree(node_map));
  PetscCheck(fclose(f) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot write %s", tmp);
  PetscCheck(rename(tmp, path) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot rename %s: %s", tmp, strerror(errno));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiVtuSeriesCreate(const char *dir, const char *basename, FsiVtuSeries *s)
{
  PetscFunctionBeginUser;
  PetscCall(PetscMemzero(s, sizeof *s));
  PetscCall(PetscStrncpy(s->dir, dir, sizeof s->dir));
  PetscCall(PetscStrncpy(s->basename, basename, sizeof s->basename));
  PetscFunctionReturn(0);
}

static PetscErrorCode WritePvd(FsiVtuSeries *s)
{
  char  path[PETSC_MAX_PATH_LEN], tmp[PETSC_MAX_PATH_LEN + 8];
  FILE *f;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(path, sizeof path, "%s/%s.pvd", s->dir, s->basename));
  PetscCall(PetscSNPrintf(tmp, sizeof tmp, "%s.tmp", path));
  f = fopen(tmp, "w");
  PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s: %s", tmp, strerror(errno));
  fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n");
  for (PetscInt i = 0; i < s->n; i++) fprintf(f, "    <DataSet timestep=\"%.10g\" part=\"0\" file=\"%s\"/>\n", (double)s->times[i], s->files[i]);
  fprintf(f, "  </Collection>\n</VTKFile>\n");
  PetscCheck(fclose(f) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot write %s", tmp);
  PetscCheck(rename(tmp, path) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot rename %s", tmp);
  PetscFunctionReturn(0);
}

static PetscErrorCode Reserve(FsiVtuSeries *s, PetscInt need)
{
  PetscFunctionBeginUser;
  if (need <= s->cap) PetscFunctionReturn(0);
  PetscInt   cap = PetscMax(need, s->cap ? 2 * s->cap : 64);
  PetscReal *times;
  char(*files)[FSI_NAME_LEN];
  PetscCall(PetscMalloc1(cap, &times));
  PetscCall(PetscMalloc1(cap, &files));
  if (s->n) {
    PetscCall(PetscArraycpy(times, s->times, s->n));
    PetscCall(PetscMemcpy(files, s->files, sizeof(*files) * s->n));
  }
  PetscCall(PetscFree(s->times));
  PetscCall(PetscFree(s->files));
  s->times = times;
  s->files = files;
  s->cap   = cap;
  PetscFunctionReturn(0);
}

PetscErrorCode FsiVtuSeriesRestore(FsiVtuSeries *s, PetscInt n, const PetscReal *times)
{
  PetscFunctionBeginUser;
  PetscCall(Reserve(s, n));
  for (PetscInt i = 0; i < n; i++) {
    PetscCall(PetscSNPrintf(s->files[i], FSI_NAME_LEN, "%s_%06d.vtu", s->basename, (int)i));
    s->times[i] = times[i];
  }
  s->n = n;
  PetscCall(WritePvd(s));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiVtuSeriesWrite(FsiVtuSeries *s, FsiMesh mesh, PetscReal t, PetscInt ncells, const PetscInt *cells, PetscInt nfields, const FsiVtuField *fields, PetscInt ncell_fields, const FsiVtuField *cell_fields)
{
  char path[PETSC_MAX_PATH_LEN];

  PetscFunctionBeginUser;
  PetscCall(Reserve(s, s->n + 1));
  /* a snapshot at the same time as the last one replaces it (restart) */
  if (s->n && s->times[s->n - 1] >= t) s->n--;
  PetscCall(PetscSNPrintf(s->files[s->n], FSI_NAME_LEN, "%s_%06d.vtu", s->basename, (int)s->n));
  s->times[s->n] = t;
  PetscCall(PetscSNPrintf(path, sizeof path, "%s/%s", s->dir, s->files[s->n]));
  PetscCall(FsiVtuWrite(path, mesh, ncells, cells, nfields, fields, ncell_fields, cell_fields));
  s->n++;
  PetscCall(WritePvd(s));
  PetscFunctionReturn(0);
}

PetscErrorCode FsiVtuSeriesDestroy(FsiVtuSeries *s)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree(s->times));
  PetscCall(PetscFree(s->files));
  PetscFunctionReturn(0);
}

/* ---------- JSON ---------- */
static void JsonKey(FsiJson *j, const char *key)
{
  if (!j->first[j->depth]) fprintf(j->f, ",");
  fprintf(j->f, "\n%*s", (int)(2 * j->depth), "");
  j->first[j->depth] = PETSC_FALSE;
  if (key) fprintf(j->f, "\"%s\": ", key);
}

PetscErrorCode FsiJsonOpen(const char *path, FsiJson *j)
{
  PetscFunctionBeginUser;
  PetscCall(PetscMemzero(j, sizeof *j));
  PetscCall(PetscStrncpy(j->path, path, sizeof j->path));
  PetscCall(PetscSNPrintf(j->tmp, sizeof j->tmp, "%s.tmp", path));
  j->f = fopen(j->tmp, "w");
  PetscCheck(j->f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s: %s", j->tmp, strerror(errno));
  j->depth    = 0;
  j->first[0] = PETSC_TRUE;
  PetscFunctionReturn(0);
}

static PetscErrorCode JsonOpen(FsiJson *j, const char *key, char brace)
{
  PetscFunctionBeginUser;
  PetscCheck(j->depth < 31, PETSC_COMM_SELF, PETSC_ERR_SUP, "JSON nesting too deep");
  if (j->depth > 0 || !j->first[0]) JsonKey(j, key);
  fputc(brace, j->f);
  j->depth++;
  j->first[j->depth] = PETSC_TRUE;
  PetscFunctionReturn(0);
}

static PetscErrorCode JsonClose(FsiJson *j, char brace)
{
  PetscFunctionBeginUser;
  j->depth--;
  fprintf(j->f, "\n%*s%c", (int)(2 * j->depth), "", brace);
  if (j->depth == 0) j->first[0] = PETSC_FALSE;
  PetscFunctionReturn(0);
}

PetscErrorCode FsiJsonBeginObject(FsiJson *j, const char *key)
{
  return JsonOpen(j, key, '{');
}
PetscErrorCode FsiJsonEndObject(FsiJson *j)
{
  return JsonClose(j, '}');
}
PetscErrorCode FsiJsonBeginArray(FsiJson *j, const char *key)
{
  return JsonOpen(j, key, '[');
}
PetscErrorCode FsiJsonEndArray(FsiJson *j)
{
  return JsonClose(j, ']');
}

PetscErrorCode FsiJsonReal(FsiJson *j, const char *key, PetscReal v)
{
  PetscFunctionBeginUser;
  JsonKey(j, key);
  if (PetscIsInfOrNanReal(v)) fprintf(j->f, "null");
  else fprintf(j->f, "%.10g", (double)v);
  PetscFunctionReturn(0);
}

PetscErrorCode FsiJsonInt(FsiJson *j, const char *key, PetscInt v)
{
  PetscFunctionBeginUser;
  JsonKey(j, key);
  fprintf(j->f, "%" PetscInt_FMT, v);
  PetscFunctionReturn(0);
}

PetscErrorCode FsiJsonBool(FsiJson *j, const char *key, PetscBool v)
{
  PetscFunctionBeginUser;
  JsonKey(j, key);
  fprintf(j->f, v ? "true" : "false");
  PetscFunctionReturn(0);
}

PetscErrorCode FsiJsonString(FsiJson *j, const char *key, const char *v)
{
  PetscFunctionBeginUser;
  JsonKey(j, key);
  fputc('"', j->f);
  for (const char *p = v; *p; p++) {
    if (*p == '"' || *p == '\\') fputc('\\', j->f);
    if ((unsigned char)*p < 0x20) fprintf(j->f, " ");
    else fputc(*p, j->f);
  }
  fputc('"', j->f);
  PetscFunctionReturn(0);
}

PetscErrorCode FsiJsonClose(FsiJson *j)
{
  PetscFunctionBeginUser;
  fprintf(j->f, "\n");
  PetscCheck(fclose(j->f) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot write %s", j->tmp);
  j->f = NULL;
  PetscCheck(rename(j->tmp, j->path) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot rename %s: %s", j->tmp, strerror(errno));
  PetscFunctionReturn(0);
}
